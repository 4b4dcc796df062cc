// `servopneu keys [PREFIX]`: the reference of every scenario key (path, allowed values,
// meaning), or of those whose path starts with PREFIX (`servopneu keys friction`).
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::app {

void add_keys_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("keys", "list every scenario key with its allowed values");
  static bool markdown = false;
  static std::string prefix;
  cmd->add_option("prefix", prefix, "only the keys whose path starts with this (e.g. axis)");
  cmd->add_flag("--markdown", markdown, "print a Markdown table (docs/scenarios.md)");
  cmd->callback([&exit_code] {
    std::size_t shown = 0;
    for (const auto& key : sim::scenario_keys()) {
      if (!key.path.starts_with(prefix)) continue;
      ++shown;
      const std::string when = key.acts_when();
      if (markdown) {
        std::cout << "| `" << key.path << "` | " << key.allowed() << " | " << key.help
                  << (when.empty() ? "" : " (" + when + ")") << " |\n";
      } else {
        std::cout << key.path << "\n    " << key.allowed() << "\n    " << key.help << "\n";
        if (!when.empty()) std::cout << "    " << when << "\n";
      }
    }
    if (shown == 0) {
      std::string sections;
      for (const auto& key : sim::scenario_keys()) {
        const std::string section = key.path.substr(0, key.path.find('.'));
        if (sections.find(" " + section + ",") == std::string::npos)
          sections += " " + section + ",";
      }
      sections.pop_back();
      std::cerr << "servopneu: error: no scenario key starts with '" << prefix
                << "'; the sections are" << sections << "\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = 0;
  });
}

}  // namespace servopneu::app
