#include "sim/run_summary.hpp"

#include <algorithm>
#include <cmath>

#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

nlohmann::json summarize_run(const Scenario& scenario, const char* kind, const Trace& trace,
                             const plant::AxisModel& axis, double wall_s) {
  const auto x = trace.column("x_m");
  const auto v = trace.column("v_m_s");
  const auto pa = trace.column("pa_pa");
  const auto pb = trace.column("pb_pa");
  const auto& state = axis.state();
  const double simulated_s = state.time_s;

  nlohmann::json plant;
  plant["final_position_mm"] = state.x_m * 1e3;
  plant["min_position_mm"] = *std::min_element(x.begin(), x.end()) * 1e3;
  plant["max_position_mm"] = *std::max_element(x.begin(), x.end()) * 1e3;
  double peak_speed = 0;
  for (double vi : v) peak_speed = std::max(peak_speed, std::abs(vi));
  plant["max_speed_m_s"] = peak_speed;
  plant["min_pressure_a_bar"] = *std::min_element(pa.begin(), pa.end()) / 1e5;
  plant["min_pressure_b_bar"] = *std::min_element(pb.begin(), pb.end()) / 1e5;
  plant["max_pressure_a_bar"] = *std::max_element(pa.begin(), pa.end()) / 1e5;
  plant["max_pressure_b_bar"] = *std::max_element(pb.begin(), pb.end()) / 1e5;
  plant["air_consumption_nl"] = state.air_from_supply_kg / kNormalAirDensityKgPerM3 * 1e3;

  nlohmann::json out;
  out["kind"] = kind;
  out["scenario"] = scenario.source;
  out["plant"] = plant;
  out["run"] = {{"samples", trace.rows()},
                {"simulated_s", simulated_s},
                {"wall_s", wall_s},
                {"real_time_factor", wall_s > 0 ? simulated_s / wall_s : 0.0},
                {"integration_steps", axis.integration_steps()}};
  out["parameters"] = scenario_to_json(scenario);
  return out;
}

}  // namespace servopneu::sim
