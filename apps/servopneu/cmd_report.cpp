// `servopneu report SCENARIO_DIR --out DIR [--jobs N] [--sweep GRID.toml ...]`: every
// scenario of the folder run in parallel, the thesis's claims judged, sweeps summarized,
// all in one self-contained DIR/index.html. Bad input writes nothing and exits 2.
#include <cstdio>
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/report/report_build.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::app {

void add_report_command(CLI::App& app, int& exit_code) {
  static sim::report::ReportOptions options;
  auto* cmd = app.add_subcommand("report", "run a folder of scenarios and write an HTML report");
  cmd->add_option("scenarios", options.scenario_dir, "folder of scenario files (and claims.toml)")
      ->required();
  cmd->add_option("--out", options.out_dir, "output folder for index.html and the runs")
      ->required();
  cmd->add_option("--jobs", options.jobs, "parallel runs (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--sweep", options.grids, "also run this grid and summarize it (repeatable)");
  cmd->add_option("--compare", options.compare_grid,
                  "run every law (and the product law's ablations) on this grid, one table");
  cmd->callback([&exit_code] {
    sim::report::PreparedReport report;
    try {
      report = sim::report::prepare_report(options);
    } catch (const sim::ScenarioError& e) {
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    try {
      const auto figures = sim::report::build_report(
          report, options, [](const std::string& label) { return sim::stderr_progress(label); });
      std::printf("servopneu: %zu experiments in %.2f s on %u threads: %.1f experiments/s\n",
                  figures.experiments, figures.experiments_s, report.data.jobs,
                  figures.experiments_s > 0 ? figures.experiments / figures.experiments_s : 0.0);
      if (figures.sweep_runs > 0)
        std::printf("servopneu: %zu sweep runs in %.2f s: %.1f runs/s\n", figures.sweep_runs,
                    figures.sweeps_s, figures.sweep_runs / figures.sweeps_s);
      if (figures.compare_runs > 0)
        std::printf("servopneu: every law on one grid: %zu runs in %.2f s: %.1f runs/s\n",
                    figures.compare_runs, figures.compare_s,
                    figures.compare_runs / figures.compare_s);
      std::printf("servopneu: report written to %s/index.html in %.2f s\n", options.out_dir.c_str(),
                  figures.total_s);
      exit_code = 0;
    } catch (const std::exception& e) {
      std::cerr << "servopneu: report failed: " << e.what() << "\n";
      exit_code = kExitRunFailed;
    }
  });
}

}  // namespace servopneu::app
