#pragma once
// The experiments of a scenario folder: every scenario file below it, loaded and checked
// before anything runs, then run in parallel, each run kept whole for the report.
#include <optional>
#include <string>
#include <vector>

#include "firmware/control/sliding_mode.hpp"
#include "sim/open_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim::report {

// The file of a folder that holds claims, not a scenario.
inline constexpr const char* kClaimsFile = "claims.toml";

struct Experiment {
  std::string name;  // the path below the folder without .toml: "fig9_10", "extra/long_move"
  std::string path;
  Scenario scenario;
  std::optional<RunResult> result;
  std::string error;  // the run threw: the twin diverged, the unit refused its parameters
};

// Every *.toml below dir (recursively) except claims.toml, sorted by name.
std::vector<std::string> find_scenario_files(const std::string& dir);

// Loads them all; throws ScenarioError at the first bad one (none is run).
std::vector<Experiment> load_experiments(const std::string& dir);

void run_experiments(std::vector<Experiment>& experiments, unsigned jobs,
                     const Progress& progress = {});

// dir/runs/<name>/trace.csv and summary.json (or error.txt for a failed run).
void write_experiment_outputs(const std::string& dir, const std::vector<Experiment>& experiments);

// The figures a report states about an experiment, from its summary: law, move, sensor.
std::string law_of(const Experiment& experiment);
std::string move_of(const Scenario& scenario);
std::string sensor_of(const Scenario& scenario);
const nlohmann::json* metrics_of(const Experiment& experiment);

// The sliding mode design the experiment's unit runs (lines, layers), if its law is one.
std::optional<fw::control::SlidingModeParams<float>> smc_of(const Experiment& experiment);

// The law's effective parameters as summary.json records them ("smc.surface.e_k" = 0.0005
// under smc_fig9_10): the controller keys of the law's parameter block.
std::vector<std::pair<std::string, nlohmann::json>> law_parameters(const Experiment& experiment);

}  // namespace servopneu::sim::report
