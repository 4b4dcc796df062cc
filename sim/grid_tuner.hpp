#pragma once
// Tuning a law's parameters over a set of cases (`servopneu tune`, docs/experiments.md
// "Tuning"): the genetic algorithm (sim/genetic_tuner.hpp) minimizes the robust cost
// (sim/robust_cost.hpp) of a parameter set over every point of a sweep grid, or over the
// one move of a scenario file. The cases are the sweep's own (load_grid, expand_grid) and
// run by its run function (run_sweep); a candidate's values reach each case as --set
// overrides through load_scenario, so they meet the checks a scenario file meets, and
// the written tuned.toml reproduces every run bit for bit.
#include <cstddef>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/genetic_tuner.hpp"
#include "sim/robust_cost.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim {

struct TuneCases {
  std::string file;                    // as given: a grid or a scenario
  bool from_grid = false;              // a grid file (it has a [sweep] section)
  Grid grid;                           // a scenario file is a grid of one point, no axes
  std::vector<std::string> overrides;  // --set, after each point's own
  std::vector<SweepPoint> points;      // with the overrides applied
};

// Reads a grid file or a closed-loop scenario file and loads every case. Throws
// ScenarioError naming the file (and the grid's line and key, as `servopneu sweep` does);
// a grid without [grid] keys is refused: it holds no operating window to tune over.
TuneCases load_tune_cases(const std::string& path, const std::vector<std::string>& overrides);

struct TunedParameter {
  const KeySpec* key = nullptr;
  ParameterBound bound;
  double initial = 0;  // the value every case has before tuning
};

// "section.key=MIN:MAX": a real-valued scenario key, MIN < MAX inside its allowed range,
// not swept by the grid nor set by --set, with one value in every case. Throws
// ScenarioError starting "--param TEXT: " and saying what is allowed.
TunedParameter parse_tuned_parameter(const std::string& text, const TuneCases& cases);
// Every text parsed, and no key given twice.
std::vector<TunedParameter> parse_tuned_parameters(const std::vector<std::string>& texts,
                                                   const TuneCases& cases);

// Refuses a parameter that changes nothing: each one alone at its MIN and at its MAX
// (the others at the cases' own values) on every case; when every run's metrics are the
// same at both ends, the law the cases run does not read it (a key of another law, or a
// part switched off), and a tune over it would spend its generations on noise. Throws
// ScenarioError "--param KEY=MIN:MAX: ..." naming the law.
void check_parameters_act(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                          unsigned jobs);

// "key=value" for each parameter, the value written so that it reads back exactly.
std::vector<std::string> parameter_overrides(const std::vector<TunedParameter>& parameters,
                                             const std::vector<double>& values);

// Runs every case with these values (jobs threads). Throws ScenarioError when a case
// refuses them (a cross-field rule of the unit's parameters).
SweepResult run_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                      const std::vector<double>& values, unsigned jobs);

// What one candidate's evaluation loads: every case's overrides with the values appended
// (the grid point's own, the --set ones, then "key=value" per parameter).
std::vector<std::vector<std::string>> candidate_overrides(
    const TuneCases& cases, const std::vector<TunedParameter>& parameters,
    const std::vector<double>& values);

// The robust cost of one candidate: each case loaded from the base scenario's table
// (`source` names it in messages) with its overrides, run on `jobs` threads and judged by
// robust_cost. +infinity when the unit refuses the values in any case (a ScenarioError
// from the loader: a cross-field rule), before anything runs. The tuner's own cost on
// this machine and a Dask worker's (python/servopneu/dask_tune.py) are this function.
double candidate_cost(const std::string& source, const toml::table& base,
                      const std::vector<std::vector<std::string>>& case_overrides,
                      const RobustCostOptions& options, unsigned jobs);

struct GridTuneOptions {
  GeneticOptions ga;
  RobustCostOptions cost;
  unsigned jobs = 0;  // threads, 0 = all cores
  // Evaluates each generation's candidates elsewhere (a Dask cluster): candidate values ->
  // their candidate_cost, in order. Empty: candidate_cost on this machine's `jobs` threads.
  BatchCostFunction evaluate;
};

struct GridTuneResult {
  GeneticResult ga;
  std::vector<double> initial;  // the cases' own values
  SweepResult initial_runs, tuned_runs;
  RobustCost initial_cost, tuned_cost;
  std::size_t runs = 0;  // positioning runs, the two final evaluations included
  double wall_s = 0;
};

// The initial values are put in the first population, so that the result is never worse
// than them (on the cases). Same seed and options: the same result whatever `jobs` is.
GridTuneResult tune_on_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                             const GridTuneOptions& options,
                             const GenerationCallback& on_generation = {});

// The evaluation of fixed values on other cases (a held-out grid).
RobustCost cost_on_cases(const TuneCases& cases, const std::vector<TunedParameter>& parameters,
                         const std::vector<double>& values, const RobustCostOptions& options,
                         unsigned jobs, SweepResult* runs = nullptr);

// tuned.toml: the base scenario with the grid's law, the --set overrides and the tuned
// values written in; `servopneu run` loads it as it is.
std::string tuned_scenario_toml(const TuneCases& cases,
                                const std::vector<TunedParameter>& parameters,
                                const std::vector<double>& values, const std::string& header);
// tuned_grid.toml: the same [grid] over base = base_file (tuned.toml beside it).
std::string tuned_grid_toml(const Grid& grid, const std::string& base_file);

}  // namespace servopneu::sim
