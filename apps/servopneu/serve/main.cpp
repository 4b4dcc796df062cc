// servopneu-serve: the program behind `servopneu serve` (the real-time twin with the PLC
// link and the operating window). It is its own executable so that the Modbus, HTTP and TLS
// libraries it needs are loaded only by the command that uses them: `servopneu run` and
// `servopneu sweep` start without them. `servopneu serve ARGS` execs `servopneu-serve serve
// ARGS` from its own folder (apps/servopneu/serve_handover.cpp); called directly, the word
// "serve" may be left out.
#include <string>
#include <vector>

#include "apps/servopneu/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"servopneu: servopneumatic positioning on a physics twin", "servopneu"};
  app.require_subcommand(1);
  int exit_code = 0;
  servopneu::app::add_serve_command(app, exit_code);
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args.front() != "serve") args.insert(args.begin(), "serve");
  // CLI11 takes the arguments in reverse order.
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : servopneu::app::kExitBadInput;
  }
  return exit_code;
}
