#include "sim/robust_cost.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace servopneu::sim {

namespace {

double number_or(const nlohmann::json& metrics, const char* key, double fallback) {
  if (!metrics.is_object() || !metrics.contains(key) || !metrics[key].is_number()) return fallback;
  const double x = metrics[key].get<double>();
  return std::isfinite(x) ? x : fallback;
}

}  // namespace

double case_window_s(const Scenario& scenario) {
  return std::max(0.0, scenario.run.duration_s - scenario.demand.at_s);
}

double case_cost_s(const SweepRun& run, double window_s) {
  if (run.run_error || !run.metrics.is_object()) return window_s + kRunErrorExtra_s;
  const bool settled = run.metrics.value("settled", false);
  const double settle_s =
      settled ? std::min(number_or(run.metrics, "settling_time_s", window_s), window_s) : window_s;
  const double counts = std::abs(number_or(run.metrics, "final_error_counts", 1e9));
  const double overshoot_mm = std::max(0.0, number_or(run.metrics, "overshoot_mm", 1e9));
  return settle_s + std::min(kCountCost_s * std::max(0.0, counts - 1.0), kTermCap_s) +
         std::min(kOvershootCost_s_per_mm * overshoot_mm, kTermCap_s);
}

std::string robust_cost_check(const RobustCostOptions& o) {
  if (!(o.quantile_percent >= 0.0 && o.quantile_percent <= 100.0))
    return "--quantile must be a percentage in [0, 100]";
  if (!(o.quantile_weight >= 0.0 && std::isfinite(o.quantile_weight)))
    return "--quantile-weight must be a finite number >= 0";
  if (!(o.fail_weight_s >= 0.0 && std::isfinite(o.fail_weight_s)))
    return "--fail-weight must be a finite number of seconds >= 0";
  return {};
}

RobustCost robust_cost(const SweepResult& result, const RobustCostOptions& o) {
  RobustCost c;
  c.cases = result.runs.size();
  double sum = 0;
  for (std::size_t i = 0; i < c.cases; ++i) {
    const SweepRun& run = result.runs[i];
    const double cost = case_cost_s(run, case_window_s(result.points[i].scenario));
    c.case_costs_s.push_back(cost);
    sum += cost;  // in case order: the same sum whatever the threads
    if (run.failure.empty()) ++c.passed;
    if (run.run_error) ++c.run_errors;
  }
  if (c.cases == 0) return c;
  c.mean_s = sum / static_cast<double>(c.cases);
  c.quantile_s = percentile(c.case_costs_s, o.quantile_percent).value_or(0.0);
  c.fail_fraction = static_cast<double>(c.cases - c.passed) / static_cast<double>(c.cases);
  c.cost_s = c.mean_s + o.quantile_weight * c.quantile_s + o.fail_weight_s * c.fail_fraction;
  return c;
}

nlohmann::json RobustCost::to_json() const {
  return {{"cost_s", cost_s},
          {"mean_case_cost_s", mean_s},
          {"quantile_case_cost_s", quantile_s},
          {"fail_fraction", fail_fraction},
          {"cases", cases},
          {"passed", passed},
          {"pass_rate", cases ? static_cast<double>(passed) / static_cast<double>(cases) : 0.0},
          {"run_errors", run_errors}};
}

std::string robust_cost_definition(const RobustCostOptions& o) {
  char text[640];
  std::snprintf(text, sizeof text,
                "J = mean(c) + %g * P%g(c) + %g s * failed fraction; c = settling time (the "
                "window after the move starts if never settled) + min(%g s * (|final error "
                "counts| - 1)+, %g s) + min(%g s/mm * overshoot, %g s); a failed run costs the "
                "window + %g s; failed = not (%s)",
                o.quantile_weight, o.quantile_percent, o.fail_weight_s, kCountCost_s, kTermCap_s,
                kOvershootCost_s_per_mm, kTermCap_s, kRunErrorExtra_s, kPassCriterion);
  return text;
}

}  // namespace servopneu::sim
