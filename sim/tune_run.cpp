#include "sim/tune_run.hpp"

#include <chrono>
#include <cstdio>
#include <sstream>

#include "sim/output_files.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::sim {

namespace {

// What summary.json says of one parameter set on one set of cases.
nlohmann::json figures(const RobustCost& cost, const SweepResult& runs) {
  nlohmann::json out = cost.to_json();
  const nlohmann::json sweep = sweep_summary(runs);
  for (const char* key : {"percentiles", "by_key", "failing"}) out[key] = sweep[key];
  return out;
}

unsigned local_jobs(const TuneRequest& request) {
  return request.tune.jobs ? request.tune.jobs : default_jobs();
}

}  // namespace

PreparedTune prepare_tune(const TuneRequest& request) {
  PreparedTune t;
  t.request = request;
  t.cases = load_tune_cases(request.cases_file, request.overrides);
  t.parameters = parse_tuned_parameters(request.params, t.cases);
  if (!request.holdout_file.empty()) {
    t.holdout = load_tune_cases(request.holdout_file, request.overrides);
    parse_tuned_parameters(request.params, t.holdout);  // the same checks there
  }
  std::vector<ParameterBound> bounds;
  for (const auto& p : t.parameters) bounds.push_back(p.bound);
  std::string why = genetic_check(bounds, request.tune.ga);
  if (why.empty()) why = robust_cost_check(request.tune.cost);
  if (!why.empty()) throw ScenarioError(why);
  check_parameters_act(t.cases, t.parameters, request.tune.jobs);
  return t;
}

TuneOutcome run_tune(const PreparedTune& t, const GenerationCallback& on_generation,
                     const BatchCostFunction& evaluate, unsigned reported_threads) {
  const unsigned jobs = local_jobs(t.request);
  GridTuneOptions options = t.request.tune;
  options.evaluate = evaluate;
  TuneOutcome out;
  out.threads = reported_threads ? reported_threads : jobs;
  out.result = tune_on_cases(t.cases, t.parameters, options, on_generation);
  if (!t.request.holdout_file.empty()) {
    SweepResult initial_runs, tuned_runs;
    const auto initial = cost_on_cases(t.holdout, t.parameters, out.result.initial, options.cost,
                                       jobs, &initial_runs);
    const auto tuned =
        cost_on_cases(t.holdout, t.parameters, out.result.ga.best, options.cost, jobs, &tuned_runs);
    out.held_out = {{"file", t.request.holdout_file},
                    {"initial", figures(initial, initial_runs)},
                    {"tuned", figures(tuned, tuned_runs)}};
  }
  return out;
}

nlohmann::json tune_summary(const PreparedTune& t, const TuneOutcome& o) {
  const auto& r = o.result;
  const auto& ga = t.request.tune.ga;
  nlohmann::json summary = {{"cases_file", t.request.cases_file},
                            {"from_grid", t.cases.from_grid},
                            {"base", t.cases.grid.base_path},
                            {"cases", t.cases.points.size()},
                            {"pass_criterion", kPassCriterion},
                            {"cost_definition", robust_cost_definition(t.request.tune.cost)},
                            {"seed", ga.seed},
                            {"generations", ga.generations},
                            {"population", ga.population},
                            {"threads", o.threads},
                            {"evaluations", r.ga.evaluations},
                            {"runs", r.runs},
                            {"wall_s", r.wall_s},
                            {"initial", figures(r.initial_cost, r.initial_runs)},
                            {"tuned", figures(r.tuned_cost, r.tuned_runs)}};
  if (!o.held_out.is_null()) summary["held_out"] = o.held_out;
  for (std::size_t i = 0; i < t.parameters.size(); ++i)
    summary["parameters"].push_back({{"key", t.parameters[i].key->path},
                                     {"min", t.parameters[i].bound.min},
                                     {"max", t.parameters[i].bound.max},
                                     {"initial", r.initial[i]},
                                     {"tuned", r.ga.best[i]}});
  return summary;
}

void write_tune(const std::string& dir, const PreparedTune& t, const TuneOutcome& o) {
  const auto& r = o.result;
  const auto& ga = t.request.tune.ga;
  std::ostringstream header;
  header << "# servopneu tune " << t.request.cases_file << " (seed " << ga.seed << ", "
         << ga.generations << " generations x " << ga.population << "): robust cost "
         << r.tuned_cost.cost_s << " s (initial " << r.initial_cost.cost_s << " s), pass rate "
         << r.tuned_cost.passed << "/" << r.tuned_cost.cases << " (initial "
         << r.initial_cost.passed << "/" << r.initial_cost.cases << ")\n# the base scenario "
         << t.cases.grid.base_path
         << " with the tuned keys written in; comments of the base are not kept.\n";
  std::ostringstream history;
  history << "generation,best_cost_s,mean_cost_s\n";
  for (std::size_t g = 0; g < r.ga.best_cost_history.size(); ++g)
    history << g << "," << number_text(r.ga.best_cost_history[g]) << ","
            << number_text(r.ga.mean_cost_history[g]) << "\n";
  ensure_output_dir(dir);
  write_file_atomically(dir + "/tuned.toml",
                        tuned_scenario_toml(t.cases, t.parameters, r.ga.best, header.str()));
  if (t.cases.from_grid)
    write_file_atomically(dir + "/tuned_grid.toml", tuned_grid_toml(t.cases.grid, "tuned.toml"));
  write_file_atomically(dir + "/history.csv", history.str());
  write_file_atomically(dir + "/summary.json", tune_summary(t, o).dump(2) + "\n");
}

std::string tune_report(const std::string& dir, const PreparedTune& t, const TuneOutcome& o) {
  const auto& r = o.result;
  std::string out;
  for (const auto& line : parameter_overrides(t.parameters, r.ga.best)) out += line + "\n";
  char text[512];
  std::snprintf(text, sizeof text,
                "servopneu: %zu runs in %.1f s; robust cost %.4g s -> %.4g s; pass %zu/%zu -> "
                "%zu/%zu on the cases",
                r.runs, r.wall_s, r.initial_cost.cost_s, r.tuned_cost.cost_s, r.initial_cost.passed,
                r.initial_cost.cases, r.tuned_cost.passed, r.tuned_cost.cases);
  out += text;
  if (!o.held_out.is_null()) {
    std::snprintf(text, sizeof text, ", %zu/%zu -> %zu/%zu held out",
                  o.held_out["initial"]["passed"].get<std::size_t>(),
                  o.held_out["initial"]["cases"].get<std::size_t>(),
                  o.held_out["tuned"]["passed"].get<std::size_t>(),
                  o.held_out["tuned"]["cases"].get<std::size_t>());
    out += text;
  }
  return out + "; written to " + dir + "\n";
}

GenerationCallback tune_progress(bool bar) {
  const auto start = std::chrono::steady_clock::now();
  return [bar, start](const GenerationReport& g) {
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

}  // namespace servopneu::sim
