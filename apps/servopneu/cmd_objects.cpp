// `servopneu objects [SECTION] [--markdown]`: the unit's object dictionary, by block
// (address, name, type, unit, access, range, default, doc). The Markdown form, with its
// markers, is what docs/plc.md holds (a test compares them).
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/object_docs.hpp"

namespace servopneu::app {

void add_objects_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("objects", "list the unit's objects (registers) by block");
  static bool markdown = false;
  static std::string only;
  cmd->add_option("section", only, "only this section (e.g. parameters)");
  cmd->add_flag("--markdown", markdown, "print Markdown with the markers of docs/plc.md");
  cmd->callback([&exit_code] {
    std::size_t shown = 0;
    std::string ids;
    for (const auto& section : sim::object_sections()) {
      ids += std::string(ids.empty() ? "" : ", ") + section.id;
      if (!only.empty() && only != section.id) continue;
      if (markdown) {
        std::cout << (shown == 0 ? "" : "\n") << sim::marked_markdown(section);
      } else {
        std::cout << (shown == 0 ? "" : "\n") << section.title << "\n\n";
        section.write(std::cout, false);
      }
      ++shown;
    }
    if (shown == 0) {
      std::cerr << "servopneu: error: no object section '" << only << "'; the sections are " << ids
                << "\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = 0;
  });
}

}  // namespace servopneu::app
