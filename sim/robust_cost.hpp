#pragma once
// The robust cost `servopneu tune` minimizes: one figure for a parameter set over a set
// of cases (the points of a grid, docs/experiments.md "Tuning"), so that a law is tuned
// for an operating window and not for one move. Every term comes from the positioning
// metrics (sim/metrics.hpp) and the sweep's pass criterion (kPassCriterion); lower is
// better, in seconds.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/sweep.hpp"

namespace servopneu::sim {

// What a case costs, in seconds of machine time: the settling time (the whole window
// after the move starts when it never settled), plus 0.05 s for every count of final
// error beyond the one the criterion allows, plus 1 s per mm of overshoot (each of those
// two capped at 5 s, so one hopeless case does not drown the others); a run that failed
// (the twin diverged, the unit refused or faulted) costs the window plus 20 s, more than
// any completed run.
inline constexpr double kCountCost_s = 0.05;
inline constexpr double kOvershootCost_s_per_mm = 1.0;
inline constexpr double kTermCap_s = 5.0;
inline constexpr double kRunErrorExtra_s = 20.0;

double case_cost_s(const SweepRun& run, double window_s);

// J = mean(c) + quantile_weight * P_q(c) + fail_weight_s * (failed cases / cases): the
// mean keeps every case in play, the high quantile (P_q, type-7 percentile) makes the
// worst corner of the window count without letting a single impossible point decide,
// and the failed fraction makes the pass criterion itself binding.
struct RobustCostOptions {
  double quantile_percent = 90.0;
  double quantile_weight = 1.0;
  double fail_weight_s = 5.0;
};

// Empty when usable, else what is wrong (naming the option).
std::string robust_cost_check(const RobustCostOptions& options);

struct RobustCost {
  double cost_s = 0;  // J
  double mean_s = 0;
  double quantile_s = 0;
  double fail_fraction = 0;
  std::size_t cases = 0;
  std::size_t passed = 0;
  std::size_t run_errors = 0;
  std::vector<double> case_costs_s;  // in case order

  nlohmann::json to_json() const;  // without the per-case costs
};

// The window of each point: from the start of the move (demand.at_s) to the end of the run.
double case_window_s(const Scenario& scenario);

RobustCost robust_cost(const SweepResult& result, const RobustCostOptions& options);

// The definition above in one sentence, with the options' values, for summary.json.
std::string robust_cost_definition(const RobustCostOptions& options);

}  // namespace servopneu::sim
