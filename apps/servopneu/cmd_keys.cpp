// `servopneu keys`: the reference of every scenario key (path, allowed values, meaning).
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::app {

void add_keys_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("keys", "list every scenario key with its allowed values");
  static bool markdown = false;
  cmd->add_flag("--markdown", markdown, "print a Markdown table (docs/scenarios.md)");
  cmd->callback([&exit_code] {
    for (const auto& key : sim::scenario_keys()) {
      if (markdown) {
        std::cout << "| `" << key.path << "` | " << key.allowed() << " | " << key.help << " |\n";
      } else {
        std::cout << key.path << "\n    " << key.allowed() << "\n    " << key.help << "\n";
      }
    }
    exit_code = 0;
  });
}

}  // namespace servopneu::app
