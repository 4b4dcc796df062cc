#pragma once
// One `servopneu tune` from its request to its files, shared by the CLI and the Python
// package (servopneu.tune, on this machine or with each generation's candidates on a Dask
// cluster), so that both check the same input with the same messages and write the same
// tuned.toml, tuned_grid.toml, history.csv and summary.json (docs/experiments.md
// "Tuning", docs/python.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/grid_tuner.hpp"

namespace servopneu::sim {

struct TuneRequest {
  std::string cases_file;              // a grid or a closed-loop scenario
  std::vector<std::string> params;     // "section.key=MIN:MAX"
  std::vector<std::string> overrides;  // --set, in every case
  std::string holdout_file;            // empty: none
  GridTuneOptions tune;                // the GA's and the cost's options, local threads
};

struct PreparedTune {
  TuneRequest request;
  TuneCases cases, holdout;
  std::vector<TunedParameter> parameters;
};

// Loads the cases (and the held-out ones), parses the parameters, checks the GA's and the
// cost's options and that every parameter acts (check_parameters_act, on the request's
// local threads). Throws ScenarioError with the CLI's message; nothing has been written.
PreparedTune prepare_tune(const TuneRequest& request);

struct TuneOutcome {
  GridTuneResult result;
  nlohmann::json held_out;  // null without a holdout
  unsigned threads = 1;     // what summary.json reports: local threads or the cluster's
};

// Tunes (each generation through `evaluate` when given, else on the local threads), then
// judges the initial and the tuned values on the cases and the held-out cases on this
// machine. Throws what a run throws.
TuneOutcome run_tune(const PreparedTune& tune, const GenerationCallback& on_generation,
                     const BatchCostFunction& evaluate = {}, unsigned reported_threads = 0);

// summary.json's content.
nlohmann::json tune_summary(const PreparedTune& tune, const TuneOutcome& outcome);
// Writes DIR/tuned.toml, DIR/tuned_grid.toml (cases from a grid), DIR/history.csv and
// DIR/summary.json, each atomically. Throws std::runtime_error naming a file.
void write_tune(const std::string& dir, const PreparedTune& tune, const TuneOutcome& outcome);
// What the command prints on stdout: the tuned "key=value" lines and the closing line.
std::string tune_report(const std::string& dir, const PreparedTune& tune,
                        const TuneOutcome& outcome);

// Progress on stderr: a bar redrawn in place (bar = true, a terminal), or one plain line
// per generation so that a log stays readable.
GenerationCallback tune_progress(bool bar);

}  // namespace servopneu::sim
