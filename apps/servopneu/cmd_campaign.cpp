// `servopneu campaign --twins N --seed S --out DIR [--jobs J] [--no-faults] [--no-law]
// [--oracle]`:
// the commissioning routine on N twins with seeded random parameters, each also with the
// installation faults, then the default law on each with its identified and with the
// nominal model (docs/commissioning.md, "Campaign"). Writes DIR/campaign.csv,
// campaign.json and campaign.md. Exit 0 when it ran (whatever the figures), 2 for bad input.
#include <cstdio>
#include <iostream>

#include "apps/servopneu/commands.hpp"
#include "sim/campaign.hpp"
#include "sim/campaign_output.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::app {

void add_campaign_command(CLI::App& app, int& exit_code) {
  static sim::CampaignOptions options;
  static bool no_faults = false, no_law = false;
  static std::string out_dir;
  auto* cmd = app.add_subcommand(
      "campaign", "commission many random twins: identification accuracy, faults, the law");
  cmd->add_option("--twins", options.twins, "number of twins (default 50)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{10000}));
  cmd->add_option("--seed", options.seed, "seed of the twins' parameters (default 1)");
  cmd->add_option("--out", out_dir, "output folder for campaign.csv, .json, .md")->required();
  cmd->add_option("--jobs", options.jobs, "parallel runs (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--twin", options.twin_scenario, "scenario the twins are drawn on")
      ->capture_default_str();
  cmd->add_option("--moves", options.move_scenario, "scenario of the law's moves")
      ->capture_default_str();
  cmd->add_flag("--no-faults", no_faults, "skip the installation-fault cases");
  cmd->add_flag("--no-law", no_law, "skip the law's moves");
  cmd->add_flag("--oracle", options.oracle,
                "diagnostic: also the law on the identified model with figures replaced by the "
                "twin's truth (never what the unit has)");
  cmd->callback([&exit_code] {
    options.faults = !no_faults;
    options.law = !no_law;
    try {
      std::cerr << "servopneu: campaign of " << options.twins << " twins, seed " << options.seed
                << "\n";
      const auto result = sim::run_campaign(
          options, {sim::stderr_progress("identify"), sim::stderr_progress("moves")});
      sim::write_campaign(out_dir, result);
      const auto s = sim::campaign_summary(result);
      std::printf("servopneu: %zu twins in %.1f s; %s commissioned; written to %s/campaign.md\n",
                  result.twins.size(), result.wall_s, s["commissioned"].dump().c_str(),
                  out_dir.c_str());
      for (const auto& g : s["goals"])
        std::printf("  %s: %s of %s\n", g["goal"].get<std::string>().c_str(),
                    g["within"].dump().c_str(), g["twins"].dump().c_str());
      for (const auto& f : s["faults"])
        std::printf("  %s detected: %s of %s, largest move %.2f mm\n",
                    f["fault"].get<std::string>().c_str(), f["detected"].dump().c_str(),
                    f["twins"].dump().c_str(), f["max_move_mm"].get<double>());
      const auto& law = s["law"];
      if (law["moves"].get<std::size_t>() > 0) {
        std::printf(
            "  product_smc pass: identified model %.1f %%, nominal model %.1f %% (over the %s "
            "feasible moves: %.1f %%, %.1f %%)\n",
            100 * law["pass_rate_identified"].get<double>(),
            100 * law["pass_rate_nominal"].get<double>(), law["feasible_moves"].dump().c_str(),
            100 * law["pass_rate_identified_feasible"].get<double>(),
            100 * law["pass_rate_nominal_feasible"].get<double>());
        if (law.contains("oracle"))
          for (const auto& o : law["oracle"]["models"])
            std::printf("  diagnostic, %s: %.1f %% (feasible %.1f %%)\n",
                        o["label"].get<std::string>().c_str(), 100 * o["pass_rate"].get<double>(),
                        100 * o["pass_rate_feasible"].get<double>());
      }
      exit_code = 0;
    } catch (const sim::ScenarioError& e) {
      std::cerr << "servopneu: error: " << e.what() << "\n";
      exit_code = kExitBadInput;
    } catch (const std::exception& e) {
      std::cerr << "servopneu: campaign failed: " << e.what() << "\n";
      exit_code = kExitRunFailed;
    }
  });
}

}  // namespace servopneu::app
