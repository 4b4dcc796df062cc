// servopneu: the command line of the servopneumatic positioning system.
#include <iostream>

#include "apps/servopneu/commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"servopneu: servopneumatic positioning on a physics twin"};
  app.require_subcommand(1);
  int exit_code = 0;
  servopneu::app::add_run_command(app, exit_code);
  servopneu::app::add_keys_command(app, exit_code);
  servopneu::app::add_serve_command(app, exit_code);
  servopneu::app::add_tune_command(app, exit_code);
  servopneu::app::add_sweep_command(app, exit_code);
  servopneu::app::add_report_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : servopneu::app::kExitBadInput;
  }
  return exit_code;
}
