// `servopneu tune GRID_OR_SCENARIO.toml --param KEY=MIN:MAX ... --out DIR`: genetic tuning
// of any law's parameters on the closed-loop twin for an operating window: the robust
// cost over every case of a sweep grid (or the one move of a scenario), seeded and
// reproducible, parallel, with its progress on stderr. Writes DIR/tuned.toml (a scenario
// `servopneu run` loads), DIR/tuned_grid.toml (the grid over it, for `servopneu sweep`),
// DIR/history.csv and DIR/summary.json (docs/experiments.md "Tuning"). With --dask the
// command hands over to the Python package (python3 -m servopneu.dask_tune), which runs
// the same tune with each generation's candidates on that dask.distributed cluster.
#include <unistd.h>

#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "apps/servopneu/python_handover.hpp"
#include "sim/scenario_error.hpp"
#include "sim/tune_run.hpp"

namespace servopneu::app {

namespace {

struct TuneOptions {
  std::string cases;
  std::vector<std::string> params;
  std::vector<std::string> overrides;
  std::string out_dir;
  std::string holdout;
  std::size_t generations = 20;
  std::size_t population = 24;
  std::uint64_t seed = 1;
  unsigned threads = 0;
  bool progress = false;
  sim::RobustCostOptions cost;
  std::string dask;
};

// The same tune with each generation's candidates on a dask.distributed cluster
// (python3 -m servopneu.dask_tune, docs/python.md); --threads is then the C++ threads of
// one candidate's cases on a worker.
int hand_over_to_dask(const TuneOptions& o) {
  std::vector<std::string> args{o.cases, "--out", o.out_dir, "--scheduler", o.dask};
  for (const auto& p : o.params) args.insert(args.end(), {"--param", p});
  for (const auto& s : o.overrides) args.insert(args.end(), {"--set", s});
  if (!o.holdout.empty()) args.insert(args.end(), {"--holdout", o.holdout});
  args.insert(args.end(), {"--generations", std::to_string(o.generations), "--population",
                           std::to_string(o.population), "--seed", std::to_string(o.seed),
                           "--quantile", sim::number_text(o.cost.quantile_percent),
                           "--quantile-weight", sim::number_text(o.cost.quantile_weight),
                           "--fail-weight", sim::number_text(o.cost.fail_weight_s)});
  if (o.threads) args.insert(args.end(), {"--jobs", std::to_string(o.threads)});
  if (o.progress) args.push_back("--progress");
  return hand_over_to_python("servopneu.dask_tune", args);
}

int tune(const TuneOptions& options) {
  sim::TuneRequest request;
  request.cases_file = options.cases;
  request.params = options.params;
  request.overrides = options.overrides;
  request.holdout_file = options.holdout;
  request.tune.ga.generations = options.generations;
  request.tune.ga.population = options.population;
  request.tune.ga.seed = options.seed;
  request.tune.cost = options.cost;
  request.tune.jobs = options.threads;
  sim::PreparedTune prepared;
  try {
    prepared = sim::prepare_tune(request);
  } catch (const sim::ScenarioError& e) {
    std::cerr << "servopneu: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const unsigned jobs = options.threads ? options.threads : sim::default_jobs();
  std::cerr << "servopneu: tuning " << prepared.parameters.size() << " parameters on "
            << prepared.cases.points.size() << " cases of " << options.cases << ": "
            << options.generations << " generations x " << options.population << " on " << jobs
            << " threads\n";
  const bool bar = options.progress || ::isatty(STDERR_FILENO) == 1;
  try {
    const sim::TuneOutcome outcome = sim::run_tune(prepared, sim::tune_progress(bar));
    sim::write_tune(options.out_dir, prepared, outcome);
    std::cout << sim::tune_report(options.out_dir, prepared, outcome);
  } catch (const std::exception& e) {
    std::cerr << "servopneu: tune failed: " << e.what() << "\n";
    return kExitRunFailed;
  }
  return 0;
}

}  // namespace

void add_tune_command(CLI::App& app, int& exit_code) {
  static TuneOptions options;
  auto* cmd = app.add_subcommand(
      "tune", "tune a law's parameters with a genetic algorithm over a grid of cases on the twin");
  cmd->add_option("cases", options.cases,
                  "grid file (the cases, docs/experiments.md) or one closed-loop scenario (TOML)")
      ->required();
  cmd->add_option("--param", options.params, "a key to tune and its bounds: section.key=MIN:MAX")
      ->required();
  cmd->add_option("--set", options.overrides, "override a key in every case");
  cmd->add_option("--out", options.out_dir, "output folder")->required();
  cmd->add_option("--holdout", options.holdout,
                  "a grid (or scenario) the tuned values are judged on too, not tuned on");
  cmd->add_option("--generations", options.generations)->capture_default_str();
  cmd->add_option("--population", options.population)->capture_default_str();
  cmd->add_option("--seed", options.seed)->capture_default_str();
  cmd->add_option("--threads,--jobs", options.threads, "threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--progress", options.progress,
                "draw the progress bar even when stderr is not a terminal");
  cmd->add_option("--quantile", options.cost.quantile_percent,
                  "the high quantile of the case costs in the robust cost, percent")
      ->capture_default_str();
  cmd->add_option("--quantile-weight", options.cost.quantile_weight,
                  "its weight in the robust cost")
      ->capture_default_str();
  cmd->add_option("--fail-weight", options.cost.fail_weight_s,
                  "seconds added per unit of the failed fraction of cases")
      ->capture_default_str();
  cmd->add_option("--dask", options.dask,
                  "evaluate each generation's candidates on this dask.distributed scheduler "
                  "(tcp://HOST:8786) through the Python package; --threads is then the C++ "
                  "threads per candidate on a worker (docs/python.md)");
  cmd->callback([&exit_code] {
    exit_code = options.dask.empty() ? tune(options) : hand_over_to_dask(options);
  });
}

}  // namespace servopneu::app
