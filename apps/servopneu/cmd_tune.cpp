// `servopneu tune SCENARIO.toml --param KEY=MIN:MAX ... --out DIR`: genetic tuning of any
// law's parameters on the closed-loop twin (the thesis's genetic algorithm method), seeded
// and reproducible. Writes DIR/tuned.toml (the keys to paste into a scenario),
// DIR/history.csv and DIR/summary.json.
#include <cmath>
#include <iostream>
#include <sstream>
#include <thread>

#include "apps/servopneu/commands.hpp"
#include "sim/closed_loop.hpp"
#include "sim/genetic_tuner.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::app {

namespace {

struct TuneOptions {
  std::string scenario;
  std::vector<std::string> params;
  std::vector<std::string> overrides;
  std::string out_dir;
  std::size_t generations = 20;
  std::size_t population = 24;
  std::uint64_t seed = 1;
  unsigned jobs = 0;
};

struct TunedKey {
  const sim::KeySpec* key;
  sim::ParameterBound bound;
};

TunedKey parse_param(const std::string& text) {
  const std::string where = "--param " + text;
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw sim::ScenarioError(where + ": expected section.key=MIN:MAX");
  const sim::KeySpec* key = sim::find_scenario_key(text.substr(0, eq));
  if (!key) throw sim::ScenarioError(where + ": unknown key '" + text.substr(0, eq) + "'");
  if (key->type != sim::KeyType::number)
    throw sim::ScenarioError(where + ": only real-valued keys can be tuned; " + key->path + " is " +
                             key->allowed());
  TunedKey tuned{key, {}};
  try {
    tuned.bound.min = std::stod(text.substr(eq + 1, colon - eq - 1));
    tuned.bound.max = std::stod(text.substr(colon + 1));
  } catch (const std::exception&) {
    throw sim::ScenarioError(where + ": MIN and MAX must be numbers");
  }
  if (!(tuned.bound.min < tuned.bound.max) || tuned.bound.min < key->min ||
      tuned.bound.max > key->max)
    throw sim::ScenarioError(where + ": need MIN < MAX within the key's range, " + key->allowed());
  return tuned;
}

// What the tuner minimizes: the integrated absolute error of the move (mm s), plus
// penalties that make the thesis's targets binding: overshoot beyond 0.5 mm and a final
// error of more than one count. A run the unit faulted on is as bad as it gets.
double move_cost(const sim::RunResult& run) {
  const auto& m = run.summary["metrics"];
  const auto t = run.trace.column("t_s");
  const auto x = run.trace.column("x_m");
  const auto y_d = run.trace.column("y_d_m");
  double iae_mm_s = 0;
  for (std::size_t i = 1; i < t.size(); ++i)
    iae_mm_s += std::abs(y_d[i] - x[i]) * 1e3 * (t[i] - t[i - 1]);
  const double overshoot = m["overshoot_mm"].get<double>();
  const double counts = std::abs(m["final_error_counts"].get<double>());
  double cost = iae_mm_s + 20.0 * std::max(0.0, overshoot - 0.5) + 0.05 * std::max(0.0, counts - 1);
  if (run.summary["unit"]["error_code"].get<int>() != 0) cost += 1e6;
  return std::isfinite(cost) ? cost : 1e9;
}

int tune(const TuneOptions& options) {
  sim::Scenario base;
  std::vector<TunedKey> tuned;
  try {
    base = sim::load_scenario(options.scenario, options.overrides);
    for (const auto& p : options.params) tuned.push_back(parse_param(p));
  } catch (const sim::ScenarioError& e) {
    std::cerr << "servopneu: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (tuned.empty() || !base.closed_loop) {
    std::cerr << "servopneu: error: tune needs a closed-loop scenario and at least one --param\n";
    return kExitBadInput;
  }
  auto scenario_for = [&](const std::vector<double>& x) {
    sim::Scenario s = base;
    for (std::size_t i = 0; i < tuned.size(); ++i) {
      sim::KeyValue v;
      v.number = x[i];
      tuned[i].key->apply(s, v);
    }
    return s;
  };
  std::vector<sim::ParameterBound> bounds;
  for (const auto& t : tuned) bounds.push_back(t.bound);
  sim::GeneticOptions ga;
  ga.generations = options.generations;
  ga.population = options.population;
  ga.seed = options.seed;
  ga.threads = options.jobs == 0 ? std::thread::hardware_concurrency() : options.jobs;
  const auto cost = [&](const std::vector<double>& x) {
    try {
      return move_cost(sim::run_closed_loop(scenario_for(x)));
    } catch (const std::exception&) {
      return 1e9;  // a parameter set the unit refuses
    }
  };
  const sim::GeneticResult result = sim::genetic_minimize(bounds, cost, ga);

  std::ostringstream toml;
  toml << "# servopneu tune " << options.scenario << " (seed " << options.seed << ", "
       << options.generations << " generations x " << options.population << "), cost "
       << result.best_cost << "\n";
  std::string section;
  for (std::size_t i = 0; i < tuned.size(); ++i) {
    const std::string& path = tuned[i].key->path;
    const auto dot = path.find('.');
    if (path.substr(0, dot) != section) {
      section = path.substr(0, dot);
      toml << "[" << section << "]\n";
    }
    toml.precision(9);
    toml << path.substr(dot + 1) << " = " << result.best[i] << "\n";
  }
  std::ostringstream history;
  history << "generation,best_cost,mean_cost\n";
  for (std::size_t g = 0; g < result.best_cost_history.size(); ++g)
    history << g << "," << result.best_cost_history[g] << "," << result.mean_cost_history[g]
            << "\n";
  const sim::RunResult best = sim::run_closed_loop(scenario_for(result.best));
  nlohmann::json summary = {{"best_cost", result.best_cost},
                            {"evaluations", result.evaluations},
                            {"metrics", best.summary["metrics"]}};
  for (std::size_t i = 0; i < tuned.size(); ++i)
    summary["best"][tuned[i].key->path] = result.best[i];
  sim::ensure_output_dir(options.out_dir);
  sim::write_file_atomically(options.out_dir + "/tuned.toml", toml.str());
  sim::write_file_atomically(options.out_dir + "/history.csv", history.str());
  sim::write_file_atomically(options.out_dir + "/summary.json", summary.dump(2) + "\n");
  std::cout << toml.str() << "servopneu: " << result.evaluations
            << " runs; metrics of the best: " << best.summary["metrics"].dump() << "\n";
  return 0;
}

}  // namespace

void add_tune_command(CLI::App& app, int& exit_code) {
  static TuneOptions options;
  auto* cmd =
      app.add_subcommand("tune", "tune a law's parameters with a genetic algorithm on the twin");
  cmd->add_option("scenario", options.scenario, "closed-loop scenario (TOML)")->required();
  cmd->add_option("--param", options.params, "a key to tune and its bounds: section.key=MIN:MAX")
      ->required();
  cmd->add_option("--set", options.overrides, "override a key of the scenario");
  cmd->add_option("--out", options.out_dir, "output folder")->required();
  cmd->add_option("--generations", options.generations)->capture_default_str();
  cmd->add_option("--population", options.population)->capture_default_str();
  cmd->add_option("--seed", options.seed)->capture_default_str();
  cmd->add_option("--jobs", options.jobs, "threads (0 = all cores)");
  cmd->callback([&exit_code] { exit_code = tune(options); });
}

}  // namespace servopneu::app
