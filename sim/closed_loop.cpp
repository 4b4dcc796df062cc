#include "sim/closed_loop.hpp"

#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "plant/axis_model.hpp"
#include "sim/loop_step.hpp"
#include "sim/metrics.hpp"
#include "sim/run_summary.hpp"
#include "sim/sensor_readout.hpp"
#include "sim/twin_hal.hpp"
#include "sim/unit_setup.hpp"
#include "sim/unit_signals.hpp"
#include "sim/virtual_plc.hpp"

namespace servopneu::sim {

const std::vector<std::string>& closed_loop_columns() {
  // The twin's columns, the unit's signals (sim/unit_signals.hpp), then the twin's friction.
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{"t_s",   "valve_cmd_v", "spool", "x_m",
                               "v_m_s", "a_m_s2",      "pa_pa", "pb_pa"};
    append_unit_signal_columns(c);
    c.emplace_back("friction_n");
    return c;
  }();
  return columns;
}

namespace {

// One row of closed_loop_columns(), after the unit's tick and before the twin moves.
void add_trace_row(TraceSink& trace, const SimUnit& unit, const TwinHal& hal,
                   const plant::AxisModel& axis) {
  const auto& snap = unit.snapshot();
  const auto& s = axis.state();
  const auto out = axis.outputs();
  std::vector<double> row{s.time_s, hal.valve_volts(), s.spool, s.x_m,
                          s.v_m_s,  out.acceleration_m_s2, s.pa_pa, s.pb_pa};
  append_unit_signals(snap, row);
  row.push_back(out.friction_force_n);
  trace.add_row(row);
}

}  // namespace

nlohmann::json run_closed_loop(const Scenario& scenario, TraceSink& trace) {
  if (trace.columns() != closed_loop_columns())
    throw std::logic_error("run_closed_loop: the trace needs closed_loop_columns()");
  const auto wall_start = std::chrono::steady_clock::now();
  plant::AxisModel axis(scenario.axis);
  axis.reset_at_rest(scenario.demand.from_m);
  TwinHal hal(scenario.axis);
  hal.power_up(axis);
  auto unit = std::make_unique<SimUnit>();
  configure_unit(scenario, *unit);
  VirtualPlc plc(scenario);

  const double period_s = scenario.run.period_s;
  const auto periods = static_cast<std::size_t>(std::llround(scenario.run.duration_s / period_s));
  LoopStep step(*unit, hal, axis, period_s, scenario.controller.computation_delay_s);

  for (std::size_t k = 0; k < periods; ++k) {
    const double t_s = static_cast<double>(k) * period_s;
    const auto plc_objects_in = [&](SimUnit& u) {
      fw::unit::PlcObjects objects = u.plc();
      plc.before_tick(t_s, u.snapshot().statusword, objects);
      u.set_plc(objects);
    };
    step(plc_objects_in, [&](const SimUnit& u) { add_trace_row(trace, u, hal, axis); });
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  nlohmann::json summary = summarize_run(scenario, "closed_loop", trace, axis, wall_s);

  // The move the metrics judge: the last set-point, from the one before it.
  const auto& points = plc.set_points();
  MoveWindow move;
  move.resolution_m = SensorReadout::resolution_of(scenario.axis.sensor);
  move.band_m =
      scenario.settling_band_m > 0 ? scenario.settling_band_m : std::max(10e-6, move.resolution_m);
  move.from_m = points.size() >= 2 ? points[points.size() - 2].second : scenario.demand.from_m;
  move.start_s = points.empty() ? 0.0 : points.back().first;
  move.target_m = points.empty() ? scenario.demand.from_m : points.back().second;
  const double air_nl = axis.state().air_from_supply_kg / kNormalAirDensityKgPerM3 * 1e3;
  summary["metrics"] = measure_positioning(trace, move, air_nl).to_json();

  const auto& snap = unit->snapshot();
  summary["unit"] = {
      {"statusword", snap.statusword},
      {"error_code", static_cast<std::uint16_t>(snap.error_code)},
      {"target_reached", (snap.statusword & (1u << 10)) != 0},
      {"missed_deadlines", snap.timing.missed_deadlines},
  };
  if (scenario.controller.commission) summary["unit"]["commissioned"] = plc.commissioned();
  return summary;
}

RunResult run_closed_loop(const Scenario& scenario) {
  RunResult result{Trace(closed_loop_columns()), {}};
  result.trace.reserve_rows(
      static_cast<std::size_t>(std::llround(scenario.run.duration_s / scenario.run.period_s)));
  result.summary = run_closed_loop(scenario, result.trace);
  return result;
}

const std::vector<std::string>& trace_columns(const Scenario& scenario) {
  return scenario.closed_loop ? closed_loop_columns() : open_loop_columns();
}

RunResult run_scenario(const Scenario& scenario) {
  return scenario.closed_loop ? run_closed_loop(scenario) : run_open_loop(scenario);
}

nlohmann::json run_scenario(const Scenario& scenario, TraceSink& trace) {
  return scenario.closed_loop ? run_closed_loop(scenario, trace) : run_open_loop(scenario, trace);
}

}  // namespace servopneu::sim
