// servopneu: the command line of the servopneumatic positioning system.
#include <iostream>
#include <string>

#include "apps/servopneu/commands.hpp"
#include "apps/servopneu/serve_handover.hpp"

namespace {

// CLI11 answers a misspelt command ("servopneu rnu") with "A subcommand is required";
// this names it and the valid ones. False when `word` is a command or an option.
bool is_unknown_command(CLI::App& app, const std::string& word) {
  if (word.empty() || word[0] == '-') return false;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    if (sub->check_name(word)) return false;
  return true;
}

std::string command_list(CLI::App& app) {
  std::string list;
  for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    list += (list.empty() ? "" : ", ") + sub->get_name();
  return list;
}

struct Command {
  const char* name;
  void (*add)(CLI::App&, int&);
};

void add_serve_listing(CLI::App& app, int&) {
  servopneu::app::add_serve_listing(app);
}

// In the order `servopneu --help` lists them.
constexpr Command kCommands[] = {{"run", servopneu::app::add_run_command},
                                 {"keys", servopneu::app::add_keys_command},
                                 {"identify", servopneu::app::add_identify_command},
                                 {"campaign", servopneu::app::add_campaign_command},
                                 {"objects", servopneu::app::add_objects_command},
                                 {"serve", add_serve_listing},
                                 {"tune", servopneu::app::add_tune_command},
                                 {"sweep", servopneu::app::add_sweep_command},
                                 {"report", servopneu::app::add_report_command}};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"servopneu: servopneumatic positioning on a physics twin", "servopneu"};
  app.require_subcommand(1);
  int exit_code = 0;
  // A command named exactly registers alone: setting up every command's options was a third
  // of the start-up's own instructions (callgrind, docs/twin.md), and a command's parse, help
  // and errors concern only its own options. Anything else (no command, --help, a
  // misspelling) sees them all.
  const Command* named = nullptr;
  for (const Command& command : kCommands)
    if (argc >= 2 && std::string(argv[1]) == command.name) named = &command;
  if (named != nullptr) {
    named->add(app, exit_code);
  } else {
    for (const Command& command : kCommands) command.add(app, exit_code);
  }
  if (argc < 2) {
    std::cout << app.help();
    return 0;
  }
  // Its own program (the Modbus, HTTP and TLS libraries load only for it).
  if (std::string(argv[1]) == "serve") return servopneu::app::hand_over_to_serve(argc, argv);
  if (is_unknown_command(app, argv[1])) {
    std::cerr << "servopneu: error: unknown command '" << argv[1] << "'; the commands are "
              << command_list(app) << " (servopneu --help)\n";
    return servopneu::app::kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : servopneu::app::kExitBadInput;
  }
  return exit_code;
}
