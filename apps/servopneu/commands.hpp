#pragma once
// Each subcommand of `servopneu` registers itself on the application.
#include <CLI/CLI.hpp>

namespace servopneu::app {

// Exit codes: 0 success, 1 the run failed, 2 bad input (scenario, key, value, argument).
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

void add_run_command(CLI::App& app, int& exit_code);
void add_keys_command(CLI::App& app, int& exit_code);
void add_identify_command(CLI::App& app, int& exit_code);
void add_objects_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);
void add_tune_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);

}  // namespace servopneu::app
