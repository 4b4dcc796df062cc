#include "sim/open_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "plant/axis_model.hpp"
#include "sim/run_summary.hpp"
#include "sim/sensor_readout.hpp"

namespace servopneu::sim {

const std::vector<std::string>& open_loop_columns() {
  static const std::vector<std::string> columns{
      "t_s",   "valve_cmd_v", "spool",    "x_m",        "v_m_s",       "a_m_s2",
      "pa_pa", "pb_pa",       "x_meas_m", "friction_n", "mdot_a_kg_s", "mdot_b_kg_s"};
  return columns;
}

nlohmann::json run_open_loop(const Scenario& scenario, TraceSink& trace) {
  if (trace.columns() != open_loop_columns())
    throw std::logic_error("run_open_loop: the trace needs open_loop_columns()");
  const auto wall_start = std::chrono::steady_clock::now();
  // No controller in this loop: integrator.long_steps = auto takes the long steps here.
  plant::AxisParams axis_params = scenario.axis;
  axis_params.integrator.long_steps = takes_long_steps(scenario, false);
  plant::AxisModel axis(axis_params);
  axis.reset_at_rest(scenario.input.start_position_m);
  SensorReadout sensor(scenario.axis);

  const double period_s = scenario.run.period_s;
  const auto periods = static_cast<std::size_t>(std::llround(scenario.run.duration_s / period_s));

  auto log = [&](double volts) {
    const auto& s = axis.state();
    const auto out = axis.outputs();
    trace.add_row({s.time_s, volts, s.spool, s.x_m, s.v_m_s, out.acceleration_m_s2, s.pa_pa,
                   s.pb_pa, sensor.position_m(), out.friction_force_n, out.mdot_a_kg_s,
                   out.mdot_b_kg_s});
  };
  sensor.observe(axis);
  log(valve_volts_at(scenario.input, 0.0));
  for (std::size_t k = 0; k < periods; ++k) {
    // The command chosen at the start of a period is held through it (zero-order hold).
    const double t_s = static_cast<double>(k) * period_s;
    plant::ActuatorCommand command;
    command.valve_volts = valve_volts_at(scenario.input, t_s);
    axis.advance(period_s, command);
    sensor.observe(axis);
    log(valve_volts_at(scenario.input, t_s + period_s));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  return summarize_run(scenario, "open_loop", trace, axis, wall_s);
}

RunResult run_open_loop(const Scenario& scenario) {
  RunResult result{Trace(open_loop_columns()), {}};
  result.trace.reserve_rows(
      static_cast<std::size_t>(std::llround(scenario.run.duration_s / scenario.run.period_s)) + 1);
  result.summary = run_open_loop(scenario, result.trace);
  return result;
}

}  // namespace servopneu::sim
