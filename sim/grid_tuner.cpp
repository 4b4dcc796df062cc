#include "sim/grid_tuner.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <sstream>

#include <toml++/toml.h>

#include "firmware/control/law_bank.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_table.hpp"
#include "sim/toml_file.hpp"

namespace servopneu::sim {

namespace {

std::string key_of(const std::string& override_text) {
  return override_text.substr(0, override_text.find('='));
}

std::string shown(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// The override's value as a TOML node; a bare word is a string, as load_scenario reads it.
toml::table value_table(const std::string& value_text) {
  try {
    return toml::parse("v = " + value_text);
  } catch (const toml::parse_error&) {
    toml::table t;
    t.insert("v", value_text);
    return t;
  }
}

// Writes "a.b.c=value" into the table, making the tables on the way.
void set_path(toml::table& root, const std::string& override_text) {
  const auto eq = override_text.find('=');
  const std::string path = override_text.substr(0, eq);
  toml::table* table = &root;
  std::size_t begin = 0;
  for (std::size_t dot; (dot = path.find('.', begin)) != std::string::npos; begin = dot + 1) {
    const std::string part = path.substr(begin, dot - begin);
    if (!table->get_as<toml::table>(part)) table->insert_or_assign(part, toml::table{});
    table = table->get_as<toml::table>(part);
  }
  toml::table parsed = value_table(override_text.substr(eq + 1));
  table->insert_or_assign(path.substr(begin), std::move(*parsed.get("v")));
}

}  // namespace

TuneCases load_tune_cases(const std::string& path, const std::vector<std::string>& overrides) {
  TuneCases cases;
  cases.file = path;
  cases.overrides = overrides;
  const toml::table root = parse_toml_file(path, "grid or scenario");
  cases.from_grid = root.contains("sweep");
  if (cases.from_grid) {
    cases.grid = load_grid(path);
    if (cases.grid.axes.empty())
      throw ScenarioError(path + ": the grid has no [grid] keys, so no cases to tune over; list " +
                          "at least one key with its values (docs/experiments.md), or tune on " +
                          "the scenario file " + cases.grid.base_path + " itself");
  } else {
    cases.grid.file = path;
    cases.grid.base_path = path;
  }
  cases.points = expand_grid(cases.grid);
  for (const auto& text : overrides)
    for (const auto& axis : cases.grid.axes)
      if (key_of(text) == axis.key || (axis.key == kStepKey && key_of(text) == "demand.to_mm"))
        throw ScenarioError("--set " + text + ": " + path + " sweeps " + axis.key +
                            "; a key the grid sweeps cannot be set for every case");
  if (!overrides.empty()) {
    for (auto& point : cases.points) {
      std::vector<std::string> all = point.overrides;
      all.insert(all.end(), overrides.begin(), overrides.end());
      point.scenario = load_scenario(cases.grid.base_path, all);
      point.overrides = std::move(all);
    }
  }
  return cases;
}

TunedParameter parse_tuned_parameter(const std::string& text, const TuneCases& cases) {
  const std::string where = "--param " + text;
  const auto eq = text.find('=');
  const auto colon = text.find(':', eq == std::string::npos ? 0 : eq);
  if (eq == std::string::npos || colon == std::string::npos)
    throw ScenarioError(where + ": expected section.key=MIN:MAX");
  const std::string path = text.substr(0, eq);
  const KeySpec* key = find_scenario_key(path);
  if (!key) {
    std::string message = where + ": unknown key '" + path + "'";
    const auto hints = closest_scenario_keys(path);
    for (std::size_t i = 0; i < hints.size(); ++i)
      message += (i ? ", " : "; did you mean ") + hints[i];
    throw ScenarioError(message + " (servopneu keys lists the scenario keys)");
  }
  if (key->type != KeyType::number)
    throw ScenarioError(where + ": only real-valued keys can be tuned; " + key->path + " is " +
                        key->allowed());
  TunedParameter p{key, {}, 0.0};
  try {
    std::size_t used_min = 0, used_max = 0;
    const std::string min_text = text.substr(eq + 1, colon - eq - 1);
    const std::string max_text = text.substr(colon + 1);
    p.bound.min = std::stod(min_text, &used_min);
    p.bound.max = std::stod(max_text, &used_max);
    if (used_min != min_text.size() || used_max != max_text.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw ScenarioError(where + ": MIN and MAX must be numbers (section.key=MIN:MAX)");
  }
  if (!(p.bound.min < p.bound.max))
    throw ScenarioError(where + ": MIN " + shown(p.bound.min) + " must be smaller than MAX " +
                        shown(p.bound.max));
  const bool below = key->min_exclusive ? !(p.bound.min > key->min) : !(p.bound.min >= key->min);
  if (below || !(p.bound.max <= key->max))
    throw ScenarioError(where + ": [" + shown(p.bound.min) + ", " + shown(p.bound.max) +
                        "] leaves the key's allowed range: " + key->allowed());
  for (const auto& axis : cases.grid.axes)
    if (axis.key == key->path)
      throw ScenarioError(where + ": " + cases.file + " sweeps " + key->path + " (" + axis.where +
                          "); a swept key cannot be tuned");
  for (const auto& o : cases.overrides)
    if (key_of(o) == key->path)
      throw ScenarioError(where + ": --set " + o + " fixes the same key; give one of them");
  for (const auto& point : cases.points) {
    const std::string why = why_without_effect(*key, point.scenario);
    if (!why.empty()) throw ScenarioError(where + ": " + key->path + " " + why);
    const nlohmann::json value = key->read(point.scenario);
    const double initial = value.is_number() ? value.get<double>() : 0.0;
    if (&point == &cases.points.front()) {
      p.initial = initial;
    } else if (initial != p.initial) {
      throw ScenarioError(where + ": " + key->path + " differs between the cases (" +
                          shown(p.initial) + " in the first, " + shown(initial) + " in case " +
                          std::to_string(point.index + 1) +
                          "): it follows each case's axis, so one value for all does not fit");
    }
  }
  return p;
}

std::vector<TunedParameter> parse_tuned_parameters(const std::vector<std::string>& texts,
                                                   const TuneCases& cases) {
  std::vector<TunedParameter> parameters;
  for (const auto& text : texts) {
    TunedParameter p = parse_tuned_parameter(text, cases);
    for (const auto& q : parameters)
      if (q.key == p.key)
        throw ScenarioError("--param " + text + ": " + p.key->path + " is given twice");
    parameters.push_back(p);
  }
  if (parameters.empty())
    throw ScenarioError("tune needs at least one --param section.key=MIN:MAX");
  return parameters;
}

std::vector<std::string> parameter_overrides(const std::vector<TunedParameter>& parameters,
                                             const std::vector<double>& values) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < parameters.size(); ++i)
    out.push_back(parameters[i].key->path + "=" + number_text(values[i]));
  return out;
}

SweepResult run_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                      const std::vector<double>& values, unsigned jobs) {
  const auto extra = parameter_overrides(parameters, values);
  std::vector<SweepPoint> points = cases.points;
  for (auto& point : points) {
    point.overrides.insert(point.overrides.end(), extra.begin(), extra.end());
    point.scenario = load_scenario(cases.grid.base_path, point.overrides);
  }
  return run_sweep(cases.grid, std::move(points), jobs);
}

std::vector<std::vector<std::string>> candidate_overrides(
    const TuneCases& cases, const std::vector<TunedParameter>& parameters,
    const std::vector<double>& values) {
  const auto extra = parameter_overrides(parameters, values);
  std::vector<std::vector<std::string>> out;
  for (const auto& point : cases.points) {
    out.push_back(point.overrides);
    out.back().insert(out.back().end(), extra.begin(), extra.end());
  }
  return out;
}

double candidate_cost(const std::string& source, const toml::table& base,
                      const std::vector<std::vector<std::string>>& case_overrides,
                      const RobustCostOptions& options, unsigned jobs) {
  SweepResult result;
  try {
    for (std::size_t i = 0; i < case_overrides.size(); ++i) {
      SweepPoint point;
      point.index = i;
      point.overrides = case_overrides[i];
      point.scenario = scenario_from_table(source, base, point.overrides);
      result.points.push_back(std::move(point));
    }
  } catch (const ScenarioError&) {
    return std::numeric_limits<double>::infinity();  // values the unit refuses
  }
  result.runs.resize(result.points.size());
  run_in_parallel(result.points.size(), jobs, [&result](std::size_t i) {
    result.runs[i] = run_sweep_point(result.points[i].scenario);
  });
  return robust_cost(result, options).cost_s;
}

void check_parameters_act(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                          unsigned jobs) {
  std::vector<double> values;
  for (const auto& p : parameters) values.push_back(p.initial);
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    std::vector<double> at_min = values, at_max = values;
    at_min[i] = parameters[i].bound.min;
    at_max[i] = parameters[i].bound.max;
    const SweepResult low = run_cases(cases, parameters, at_min, jobs);
    const SweepResult high = run_cases(cases, parameters, at_max, jobs);
    bool differs = false;
    for (std::size_t k = 0; k < low.runs.size() && !differs; ++k)
      differs = low.runs[k].metrics != high.runs[k].metrics ||
                low.runs[k].failure != high.runs[k].failure;
    if (differs) continue;
    const auto& unit = cases.points.front().scenario.controller.unit;
    const std::string law = fw::control::choice_name({unit.law_kind, unit.law.smc_configuration});
    throw ScenarioError("--param " + parameters[i].key->path + "=" +
                        number_text(parameters[i].bound.min) + ":" +
                        number_text(parameters[i].bound.max) + ": no effect on any of the " +
                        std::to_string(low.runs.size()) + " cases of " + cases.file +
                        " (every run's metrics are the same at MIN and at MAX): the law they "
                        "run, " +
                        law +
                        ", does not read it; tune a key of that law's own "
                        "section (servopneu keys)");
  }
}

RobustCost cost_on_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                         const std::vector<double>& values, const RobustCostOptions& options,
                         unsigned jobs, SweepResult* runs) {
  SweepResult result = run_cases(cases, parameters, values, jobs);
  RobustCost cost = robust_cost(result, options);
  if (runs) *runs = std::move(result);
  return cost;
}

GridTuneResult tune_on_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                             const GridTuneOptions& options,
                             const GenerationCallback& on_generation) {
  const auto start = std::chrono::steady_clock::now();
  const unsigned jobs = options.jobs == 0 ? default_jobs() : options.jobs;
  // Parallel over the cases of a candidate when there are enough of them, else over the
  // candidates: either way each cost lands in its own slot, so the threads change nothing.
  const bool over_cases = cases.points.size() >= jobs;
  GeneticOptions ga = options.ga;
  ga.threads = over_cases ? 1 : jobs;
  const unsigned case_jobs = over_cases ? jobs : 1;

  GridTuneResult r;
  std::vector<ParameterBound> bounds;
  for (const auto& p : parameters) {
    bounds.push_back(p.bound);
    r.initial.push_back(p.initial);
  }
  ga.initial.insert(ga.initial.begin(), r.initial);
  const toml::table base = parse_toml_file(cases.grid.base_path, "scenario");
  const auto cost = [&](const std::vector<double>& x) {
    return candidate_cost(cases.grid.base_path, base, candidate_overrides(cases, parameters, x),
                          options.cost, case_jobs);
  };
  r.ga = options.evaluate ? genetic_minimize_batch(bounds, options.evaluate, ga, on_generation)
                          : genetic_minimize(bounds, cost, ga, on_generation);
  // The initial values may lie outside the bounds; they are judged as they are.
  r.initial_cost = cost_on_cases(cases, parameters, r.initial, options.cost, jobs, &r.initial_runs);
  r.tuned_cost = cost_on_cases(cases, parameters, r.ga.best, options.cost, jobs, &r.tuned_runs);
  r.runs = (r.ga.evaluations + 2) * cases.points.size();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string tuned_scenario_toml(const TuneCases& cases,
                                const std::vector<TunedParameter>& parameters,
                                const std::vector<double>& values, const std::string& header) {
  toml::table root = parse_toml_file(cases.grid.base_path, "scenario");
  std::vector<std::string> overrides;
  if (!cases.grid.law.empty()) overrides.push_back("controller.law=\"" + cases.grid.law + "\"");
  overrides.insert(overrides.end(), cases.overrides.begin(), cases.overrides.end());
  const auto tuned = parameter_overrides(parameters, values);
  overrides.insert(overrides.end(), tuned.begin(), tuned.end());
  for (const auto& text : overrides) set_path(root, text);
  std::ostringstream out;
  out << header << root << "\n";
  return out.str();
}

std::string tuned_grid_toml(const Grid& grid, const std::string& base_file) {
  toml::table sweep{{"base", base_file}};
  if (!grid.law.empty()) sweep.insert("law", grid.law);
  std::ostringstream out;
  out << "# " << grid.file << "'s cases over the tuned scenario: servopneu sweep THIS --out DIR\n"
      << toml::table{{"sweep", sweep}} << "\n\n[grid]\n";
  for (const auto& axis : grid.axes) {
    out << '"' << axis.key << "\" = [";  // quoted: a dotted grid key is one key
    for (std::size_t i = 0; i < axis.values.size(); ++i) out << (i ? ", " : "") << axis.values[i];
    out << "]\n";
  }
  return out.str();
}

}  // namespace servopneu::sim
