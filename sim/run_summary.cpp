#include "sim/run_summary.hpp"

#include <algorithm>
#include <cmath>

#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

nlohmann::json summarize_run(const Scenario& scenario, const char* kind, const TraceSink& trace,
                             const plant::AxisModel& axis, double wall_s) {
  const std::size_t c_x = trace.column_index("x_m");
  const std::size_t c_v = trace.column_index("v_m_s");
  const std::size_t c_pa = trace.column_index("pa_pa");
  const std::size_t c_pb = trace.column_index("pb_pa");
  const auto& state = axis.state();
  const double simulated_s = state.time_s;

  // Running extremes in one pass; like std::min_element, only a strictly smaller (larger)
  // value replaces the first one.
  struct Range {
    double lo = 0, hi = 0;
    void add(double v, bool first) {
      if (first || v < lo) lo = v;
      if (first || hi < v) hi = v;
    }
  };
  Range x, pa, pb;
  double peak_speed = 0;
  bool first = true;
  trace.for_each_row([&](const double* row) {
    x.add(row[c_x], first);
    pa.add(row[c_pa], first);
    pb.add(row[c_pb], first);
    peak_speed = std::max(peak_speed, std::abs(row[c_v]));
    first = false;
  });

  nlohmann::json plant;
  plant["final_position_mm"] = state.x_m * 1e3;
  plant["min_position_mm"] = x.lo * 1e3;
  plant["max_position_mm"] = x.hi * 1e3;
  plant["max_speed_m_s"] = peak_speed;
  plant["min_pressure_a_bar"] = pa.lo / 1e5;
  plant["min_pressure_b_bar"] = pb.lo / 1e5;
  plant["max_pressure_a_bar"] = pa.hi / 1e5;
  plant["max_pressure_b_bar"] = pb.hi / 1e5;
  plant["air_consumption_nl"] = state.air_from_supply_kg / kNormalAirDensityKgPerM3 * 1e3;

  nlohmann::json out;
  out["kind"] = kind;
  out["scenario"] = scenario.source;
  out["plant"] = plant;
  out["run"] = {{"samples", trace.rows()},
                {"simulated_s", simulated_s},
                {"wall_s", wall_s},
                {"real_time_factor", wall_s > 0 ? simulated_s / wall_s : 0.0},
                {"integration_steps", axis.integration_steps()},
                // What integrator.long_steps (auto: open loop only) came to, and how often
                // a tick was taken in long steps or refused and redone in fixed steps.
                {"long_steps", axis.params().integrator.long_steps},
                {"long_steps_taken", axis.long_steps_taken()},
                {"long_steps_refused", axis.long_steps_refused()}};
  out["parameters"] = scenario_to_json(scenario);
  return out;
}

}  // namespace servopneu::sim
