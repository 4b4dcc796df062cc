// `servopneu tune GRID_OR_SCENARIO.toml --param KEY=MIN:MAX ... --out DIR`: genetic tuning
// of any law's parameters on the closed-loop twin for an operating window: the robust
// cost over every case of a sweep grid (or the one move of a scenario), seeded and
// reproducible, parallel, with its progress on stderr. Writes DIR/tuned.toml (a scenario
// `servopneu run` loads), DIR/tuned_grid.toml (the grid over it, for `servopneu sweep`),
// DIR/history.csv and DIR/summary.json (docs/experiments.md "Tuning").
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/servopneu/commands.hpp"
#include "sim/grid_tuner.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario_error.hpp"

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
};

// A bar redrawn in place on a terminal (or with --progress), one plain line per
// generation otherwise, so that a log stays readable.
sim::GenerationCallback generation_progress(bool bar) {
  const auto start = std::chrono::steady_clock::now();
  return [bar, start](const sim::GenerationReport& g) {
    const double elapsed_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // Generation 0 (the initial population) is one of generations + 1 equal rounds.
    const double rounds = static_cast<double>(g.generations + 1);
    const double done = static_cast<double>(g.generation + 1);
    const double eta_s = elapsed_s / done * (rounds - done);
    if (bar) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / rounds);
      std::fprintf(stderr, "\rtune [%s%s] generation %zu/%zu  best cost %.4g s  %.0f s left ",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(),
                   g.generation, g.generations, g.best_cost, eta_s);
      if (g.generation == g.generations) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr,
                   "tune: generation %zu/%zu, best cost %.6g s, %zu candidates, %.1f s, "
                   "about %.0f s left\n",
                   g.generation, g.generations, g.best_cost, g.evaluations, elapsed_s, eta_s);
    }
    std::fflush(stderr);
  };
}

// What summary.json says of one parameter set on one set of cases.
nlohmann::json figures(const sim::RobustCost& cost, const sim::SweepResult& runs) {
  nlohmann::json out = cost.to_json();
  const nlohmann::json sweep = sim::sweep_summary(runs);
  for (const char* key : {"percentiles", "by_key", "failing"}) out[key] = sweep[key];
  return out;
}

int tune(const TuneOptions& options) {
  sim::TuneCases cases, holdout;
  std::vector<sim::TunedParameter> parameters;
  sim::GridTuneOptions tune;
  tune.ga.generations = options.generations;
  tune.ga.population = options.population;
  tune.ga.seed = options.seed;
  tune.cost = options.cost;
  tune.jobs = options.threads;
  try {
    cases = sim::load_tune_cases(options.cases, options.overrides);
    parameters = sim::parse_tuned_parameters(options.params, cases);
    if (!options.holdout.empty()) {
      holdout = sim::load_tune_cases(options.holdout, options.overrides);
      sim::parse_tuned_parameters(options.params, holdout);  // the same checks there
    }
    std::vector<sim::ParameterBound> bounds;
    for (const auto& p : parameters) bounds.push_back(p.bound);
    std::string why = sim::genetic_check(bounds, tune.ga);
    if (why.empty()) why = sim::robust_cost_check(tune.cost);
    if (!why.empty()) throw sim::ScenarioError(why);
    sim::check_parameters_act(cases, parameters, options.threads);
  } catch (const sim::ScenarioError& e) {
    std::cerr << "servopneu: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  const unsigned jobs = options.threads ? options.threads : sim::default_jobs();
  std::cerr << "servopneu: tuning " << parameters.size() << " parameters on " << cases.points.size()
            << " cases of " << options.cases << ": " << options.generations << " generations x "
            << options.population << " on " << jobs << " threads\n";
  const bool bar = options.progress || ::isatty(STDERR_FILENO) == 1;
  sim::GridTuneResult result;
  nlohmann::json held_out;
  try {
    result = sim::tune_on_cases(cases, parameters, tune, generation_progress(bar));
    if (!options.holdout.empty()) {
      sim::SweepResult initial_runs, tuned_runs;
      const auto initial =
          sim::cost_on_cases(holdout, parameters, result.initial, tune.cost, jobs, &initial_runs);
      const auto tuned =
          sim::cost_on_cases(holdout, parameters, result.ga.best, tune.cost, jobs, &tuned_runs);
      held_out = {{"file", options.holdout},
                  {"initial", figures(initial, initial_runs)},
                  {"tuned", figures(tuned, tuned_runs)}};
    }
  } catch (const std::exception& e) {
    std::cerr << "servopneu: tune failed: " << e.what() << "\n";
    return kExitRunFailed;
  }

  std::ostringstream header;
  header << "# servopneu tune " << options.cases << " (seed " << options.seed << ", "
         << options.generations << " generations x " << options.population << "): robust cost "
         << result.tuned_cost.cost_s << " s (initial " << result.initial_cost.cost_s
         << " s), pass rate " << result.tuned_cost.passed << "/" << result.tuned_cost.cases
         << " (initial " << result.initial_cost.passed << "/" << result.initial_cost.cases
         << ")\n# the base scenario " << cases.grid.base_path
         << " with the tuned keys written in; comments of the base are not kept.\n";
  std::ostringstream history;
  history << "generation,best_cost_s,mean_cost_s\n";
  for (std::size_t g = 0; g < result.ga.best_cost_history.size(); ++g)
    history << g << "," << sim::number_text(result.ga.best_cost_history[g]) << ","
            << sim::number_text(result.ga.mean_cost_history[g]) << "\n";
  nlohmann::json summary = {{"cases_file", options.cases},
                            {"from_grid", cases.from_grid},
                            {"base", cases.grid.base_path},
                            {"cases", cases.points.size()},
                            {"pass_criterion", sim::kPassCriterion},
                            {"cost_definition", sim::robust_cost_definition(tune.cost)},
                            {"seed", options.seed},
                            {"generations", options.generations},
                            {"population", options.population},
                            {"threads", jobs},
                            {"evaluations", result.ga.evaluations},
                            {"runs", result.runs},
                            {"wall_s", result.wall_s},
                            {"initial", figures(result.initial_cost, result.initial_runs)},
                            {"tuned", figures(result.tuned_cost, result.tuned_runs)}};
  if (!held_out.is_null()) summary["held_out"] = held_out;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    summary["parameters"].push_back({{"key", parameters[i].key->path},
                                     {"min", parameters[i].bound.min},
                                     {"max", parameters[i].bound.max},
                                     {"initial", result.initial[i]},
                                     {"tuned", result.ga.best[i]}});
  try {
    sim::ensure_output_dir(options.out_dir);
    sim::write_file_atomically(
        options.out_dir + "/tuned.toml",
        sim::tuned_scenario_toml(cases, parameters, result.ga.best, header.str()));
    if (cases.from_grid)
      sim::write_file_atomically(options.out_dir + "/tuned_grid.toml",
                                 sim::tuned_grid_toml(cases.grid, "tuned.toml"));
    sim::write_file_atomically(options.out_dir + "/history.csv", history.str());
    sim::write_file_atomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  } catch (const std::exception& e) {
    std::cerr << "servopneu: tune failed: " << e.what() << "\n";
    return kExitRunFailed;
  }
  for (const auto& line : sim::parameter_overrides(parameters, result.ga.best))
    std::cout << line << "\n";
  std::printf(
      "servopneu: %zu runs in %.1f s; robust cost %.4g s -> %.4g s; pass %zu/%zu -> %zu/%zu on "
      "the cases",
      result.runs, result.wall_s, result.initial_cost.cost_s, result.tuned_cost.cost_s,
      result.initial_cost.passed, result.initial_cost.cases, result.tuned_cost.passed,
      result.tuned_cost.cases);
  if (!held_out.is_null())
    std::printf(", %zu/%zu -> %zu/%zu held out", held_out["initial"]["passed"].get<std::size_t>(),
                held_out["initial"]["cases"].get<std::size_t>(),
                held_out["tuned"]["passed"].get<std::size_t>(),
                held_out["tuned"]["cases"].get<std::size_t>());
  std::printf("; written to %s\n", options.out_dir.c_str());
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
  cmd->callback([&exit_code] { exit_code = tune(options); });
}

}  // namespace servopneu::app
