// `servopneu identify SCENARIO.toml --out DIR [--set key=value ...]`: the unit's
// commissioning routine on the twin; writes DIR/identified.json (each identified value
// beside the twin's true one and the relative error) and DIR/trace.csv. Exit 0 when the
// routine finished, 1 when it stopped on an error code (the movement test's verdicts
// among them), 2 for bad input.
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/identify_run.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/trace_file.hpp"

namespace servopneu::app {

void add_identify_command(CLI::App& app, int& exit_code) {
  static ScenarioRunOptions options;
  auto* cmd = app.add_subcommand("identify", "commission the twin: movement test, identification");
  add_scenario_run_options(cmd, options, "output folder for identified.json and trace.csv");
  cmd->callback([&exit_code] {
    sim::Scenario scenario;
    try {
      scenario = sim::load_scenario(options.scenario, options.overrides);
      const auto cfg = sim::commissioning_config(scenario);
      if (!fw::commissioning::valid(cfg))
        throw sim::ScenarioError(
            options.scenario + ": the commissioning refuses this axis: controller.soft_limit_min " +
            "to controller.soft_limit_max span " +
            std::to_string((cfg.soft_max_m - cfg.soft_min_m) * 1e3) +
            " mm (at least 40 mm needed), or the preset's data-sheet model is out of range");
    } catch (const sim::ScenarioError& e) {
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
      return;
    }
    try {
      sim::ensure_output_dir(options.out_dir);
      sim::TraceFile trace(options.out_dir + "/trace.csv", sim::identify_columns());
      const sim::IdentifyOutcome out = sim::run_identify(scenario, trace);
      trace.commit();
      sim::write_file_atomically(options.out_dir + "/identified.json",
                                 out.identified.dump(2) + "\n");
      const auto& r = out.result;
      if (r.status == fw::commissioning::CommissioningStatus::done) {
        std::cout << "servopneu: commissioning done in " << out.identified["duration_s"]
                  << " s, written to " << options.out_dir << "\n";
        exit_code = 0;
      } else {
        std::cout << "servopneu: commissioning stopped: error " << static_cast<int>(r.error) << ": "
                  << fw::commissioning::error_text(r.error) << " (written to " << options.out_dir
                  << ")\n";
        exit_code = kExitRunFailed;
      }
    } catch (const std::exception& e) {
      std::cerr << "servopneu: identify failed: " << e.what() << "\n";
      exit_code = kExitRunFailed;
    }
  });
}

}  // namespace servopneu::app
