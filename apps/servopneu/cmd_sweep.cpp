// `servopneu sweep GRID.toml --out DIR [--jobs N] [--dask ADDRESS]`: a base scenario over
// the cartesian product of a grid's values, in parallel; DIR/runs.csv and DIR/summary.json.
// The whole grid is checked first: a bad key or value writes nothing and exits 2. With
// --dask the command hands over to the Python package (python3 -m servopneu.dask_sweep,
// docs/python.md), which runs the grid in chunks on that dask.distributed cluster.
#include <cstdio>
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "apps/servopneu/python_handover.hpp"
#include "sim/scenario_error.hpp"
#include "sim/sweep.hpp"

namespace servopneu::app {

namespace {

struct SweepOptions {
  std::string grid;
  std::string out_dir;
  unsigned jobs = 0;
  std::string dask;
};

int hand_over_to_dask(const SweepOptions& options) {
  std::vector<std::string> args{options.grid, "--out", options.out_dir, "--scheduler",
                                options.dask};
  if (options.jobs) args.insert(args.end(), {"--jobs", std::to_string(options.jobs)});
  return hand_over_to_python("servopneu.dask_sweep", args);
}

}  // namespace

void add_sweep_command(CLI::App& app, int& exit_code) {
  static SweepOptions options;
  auto* cmd = app.add_subcommand("sweep", "run a scenario over a grid of key values");
  cmd->add_option("grid", options.grid, "grid file (TOML, docs/experiments.md)")->required();
  cmd->add_option("--out", options.out_dir, "output folder for runs.csv and summary.json")
      ->required();
  cmd->add_option("--jobs", options.jobs, "parallel runs (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--dask", options.dask,
                  "run on this dask.distributed scheduler (tcp://HOST:8786) through the Python "
                  "package; --jobs is then the C++ threads per chunk (docs/python.md)");
  cmd->callback([&exit_code] {
    if (!options.dask.empty()) {
      exit_code = hand_over_to_dask(options);
      return;
    }
    sim::Grid grid;
    std::vector<sim::SweepPoint> points;
    try {
      grid = sim::load_grid(options.grid);
      points = sim::expand_grid(grid);
    } catch (const sim::ScenarioError& e) {
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    try {
      const unsigned jobs = options.jobs ? options.jobs : sim::default_jobs();
      std::cerr << "servopneu: " << points.size() << " runs of " << grid.base_path << " on " << jobs
                << " threads\n";
      const auto result =
          sim::run_sweep(grid, std::move(points), jobs, sim::stderr_progress("sweep"));
      sim::write_sweep(options.out_dir, result);
      const auto summary = sim::sweep_summary(result);
      std::printf(
          "servopneu: %zu runs in %.2f s on %u threads (%.1f runs/s); %zu pass (%.1f %%: %s); %zu "
          "run errors; written to %s\n",
          result.runs.size(), result.wall_s, result.jobs, summary["runs_per_s"].get<double>(),
          summary["passed"].get<std::size_t>(), 100.0 * summary["pass_rate"].get<double>(),
          sim::kPassCriterion, summary["run_errors"].get<std::size_t>(), options.out_dir.c_str());
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "servopneu: sweep failed: " << e.what() << "\n";
      exit_code = kExitRunFailed;
    }
  });
}

}  // namespace servopneu::app
