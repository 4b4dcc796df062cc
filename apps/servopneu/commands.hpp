#pragma once
// Each subcommand of `servopneu` registers itself on the application.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace servopneu::app {

// Exit codes: 0 success, 1 the run failed, 2 bad input (scenario, key, value, argument).
inline constexpr int kExitRunFailed = 1;
inline constexpr int kExitBadInput = 2;

// What a command that runs one scenario into an output folder takes (run, identify).
struct ScenarioRunOptions {
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> overrides;
};

inline void add_scenario_run_options(CLI::App* cmd, ScenarioRunOptions& options,
                                     const char* out_help) {
  cmd->add_option("scenario", options.scenario, "scenario file (TOML)")->required();
  cmd->add_option("--out", options.out_dir, out_help)->required();
  cmd->add_option("--set", options.overrides, "override a key: section.key=value (repeatable)");
}

void add_run_command(CLI::App& app, int& exit_code);
void add_keys_command(CLI::App& app, int& exit_code);
void add_identify_command(CLI::App& app, int& exit_code);
void add_campaign_command(CLI::App& app, int& exit_code);
void add_objects_command(CLI::App& app, int& exit_code);
void add_serve_command(CLI::App& app, int& exit_code);
void add_tune_command(CLI::App& app, int& exit_code);
void add_sweep_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);

}  // namespace servopneu::app
