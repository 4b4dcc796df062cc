// `servopneu run SCENARIO.toml --out DIR [--set key=value ...]`: one run on the twin,
// writing DIR/trace.csv and DIR/summary.json. Bad input writes nothing; a failed run
// leaves earlier results in DIR as they were.
#include <cmath>
#include <future>
#include <iostream>
#include <memory>

#include "apps/servopneu/commands.hpp"
#include "sim/closed_loop.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/trace_file.hpp"
#include "sim/unit_setup.hpp"

namespace servopneu::app {

void add_run_command(CLI::App& app, int& exit_code) {
  static ScenarioRunOptions options;
  auto* cmd = app.add_subcommand("run", "run one scenario on the twin");
  add_scenario_run_options(cmd, options, "output folder for trace.csv and summary.json");
  cmd->callback([&exit_code] {
    sim::Scenario scenario;
    try {
      scenario = sim::load_scenario(options.scenario, options.overrides);
    } catch (const sim::ScenarioError& e) {
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    try {
      if (scenario.closed_loop) {
        // Parameters the unit refuses are bad input: found before any output is opened.
        auto unit = std::make_unique<sim::SimUnit>();
        sim::configure_unit(scenario, *unit);
      }
      // The trace streams to disk as it is made (bounded memory for any duration) and
      // appears, with the summary, only once the run is complete.
      sim::ensure_output_dir(options.out_dir);
      sim::TraceFile trace(options.out_dir + "/trace.csv", sim::trace_columns(scenario));
      trace.reserve_rows(static_cast<std::size_t>(
          std::llround(scenario.run.duration_s / scenario.run.period_s) + 1));
      const nlohmann::json summary = sim::run_scenario(scenario, trace);
      // The trace's fsync waits for the disk, not the CPU: it runs while the summary is
      // formatted, written and synced. Both files are renamed into place only once both
      // are on disk, so an error in either leaves the earlier results as they were.
      sim::AtomicFile summary_file(options.out_dir + "/summary.json");
      auto trace_synced = std::async(std::launch::async, [&trace] { trace.sync(); });
      summary_file.write(summary.dump(2) + "\n");
      summary_file.sync();
      trace_synced.get();
      trace.publish();
      summary_file.publish();
      std::cout << "servopneu: " << trace.rows() << " samples written to " << options.out_dir
                << "\n";
      exit_code = 0;
    } catch (const sim::ScenarioError& e) {  // parameters the unit itself refuses
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "servopneu: run failed: " << e.what() << "\n";
      exit_code = kExitRunFailed;
    }
  });
}

}  // namespace servopneu::app
