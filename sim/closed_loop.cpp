#include "sim/closed_loop.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "plant/axis_model.hpp"
#include "sim/axis_model_json.hpp"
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

// One row of closed_loop_columns(), after the unit's tick and before the twin moves; `row`
// is reused from tick to tick (no allocation per row).
void add_trace_row(TraceSink& trace, const SimUnit& unit, const TwinHal& hal,
                   const plant::AxisModel& axis, std::vector<double>& row) {
  const auto& snap = unit.snapshot();
  const auto& s = axis.state();
  const auto out = axis.outputs();
  row.assign({s.time_s, hal.valve_volts(), s.spool, s.x_m, s.v_m_s, out.acceleration_m_s2, s.pa_pa,
              s.pb_pa});
  append_unit_signals(snap, row);
  row.push_back(out.friction_force_n);
  trace.add_row(row);
}

// What one closed-loop run is made of: the twin, the unit, the virtual PLC.
struct ClosedLoopRig {
  explicit ClosedLoopRig(const Scenario& scenario)
      : axis(scenario.axis), hal(scenario.axis), unit(std::make_unique<SimUnit>()), plc(scenario) {
    axis.reset_at_rest(scenario.demand.from_m);
    hal.power_up(axis);
    configure_unit(scenario, *unit);
  }
  plant::AxisModel axis;
  TwinHal hal;
  std::unique_ptr<SimUnit> unit;
  VirtualPlc plc;
};

// Every period of the run: the PLC's objects in, the unit's tick, row(unit) after it, the
// twin over the period.
template <typename Row>
void run_periods(const Scenario& scenario, ClosedLoopRig& rig, Row&& row) {
  const double period_s = scenario.run.period_s;
  const auto periods = static_cast<std::size_t>(std::llround(scenario.run.duration_s / period_s));
  LoopStep step(*rig.unit, rig.hal, rig.axis, period_s, scenario.controller.computation_delay_s);
  for (std::size_t k = 0; k < periods; ++k) {
    const double t_s = static_cast<double>(k) * period_s;
    const auto plc_objects_in = [&](SimUnit& u) {
      fw::unit::PlcObjects objects = u.plc();
      rig.plc.before_tick(t_s, u.snapshot().statusword, objects);
      u.set_plc(objects);
    };
    step(plc_objects_in, row);
  }
}

// The move the metrics judge: the last set-point, from the one before it.
PositioningMetrics measure_run(const Scenario& scenario, const ClosedLoopRig& rig,
                               const TraceSink& trace) {
  const auto& points = rig.plc.set_points();
  MoveWindow move;
  move.resolution_m = SensorReadout::resolution_of(scenario.axis.sensor);
  move.band_m =
      scenario.settling_band_m > 0 ? scenario.settling_band_m : std::max(10e-6, move.resolution_m);
  move.from_m = points.size() >= 2 ? points[points.size() - 2].second : scenario.demand.from_m;
  move.start_s = points.empty() ? 0.0 : points.back().first;
  move.target_m = points.empty() ? scenario.demand.from_m : points.back().second;
  const double air_nl = rig.axis.state().air_from_supply_kg / kNormalAirDensityKgPerM3 * 1e3;
  return measure_positioning(trace, move, air_nl);
}

// The columns measure_positioning reads (metrics.hpp), taken from a full row.
const std::vector<std::string>& metric_columns() {
  static const std::vector<std::string> columns{"t_s",   "x_m",   "x_meas_m",    "u",
                                                "pa_pa", "pb_pa", "y_d_dot_m_s", "y_d_ddot_m_s2"};
  return columns;
}

}  // namespace

nlohmann::json run_closed_loop(const Scenario& scenario, TraceSink& trace) {
  if (trace.columns() != closed_loop_columns())
    throw std::logic_error("run_closed_loop: the trace needs closed_loop_columns()");
  const auto wall_start = std::chrono::steady_clock::now();
  ClosedLoopRig rig(scenario);
  std::vector<double> row;
  row.reserve(closed_loop_columns().size());
  run_periods(scenario, rig,
              [&](const SimUnit& u) { add_trace_row(trace, u, rig.hal, rig.axis, row); });
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  nlohmann::json summary = summarize_run(scenario, "closed_loop", trace, rig.axis, wall_s);
  summary["metrics"] = measure_run(scenario, rig, trace).to_json();

  const auto& snap = rig.unit->snapshot();
  summary["unit"] = {
      {"statusword", snap.statusword},
      {"error_code", static_cast<std::uint16_t>(snap.error_code)},
      {"target_reached", (snap.statusword & (1u << 10)) != 0},
      {"missed_deadlines", snap.timing.missed_deadlines},
  };
  if (scenario.controller.commission) summary["unit"]["commissioned"] = rig.plc.commissioned();
  // The model the unit scheduled on at the end: the data sheet's where the scenario left the
  // rows at their defaults (parameters shows the scenario's rows), or the identified one.
  const auto& model = rig.unit->parameters().axis_model;
  summary["unit"]["axis_model"] = axis_model_json(model.model);
  summary["unit"]["axis_model"]["identified"] = model.identified != 0;
  return summary;
}

nlohmann::json closed_loop_metrics(const Scenario& scenario) {
  // The same run as run_closed_loop, keeping only the columns the metrics read (no
  // friction and acceleration outputs, no summary): the same doubles reach
  // measure_positioning, so the metrics are the same bit for bit (tests/sim).
  ClosedLoopRig rig(scenario);
  std::vector<std::string> unit_columns;
  append_unit_signal_columns(unit_columns);
  // Where each kept column comes from: the twin's state or the unit's signals.
  enum class From { time, position, pressure_a, pressure_b, unit };
  struct Source {
    From from;
    std::size_t unit_index;
  };
  std::vector<std::string> kept;
  std::vector<Source> sources;
  for (const std::string& name : metric_columns()) {
    const auto at = std::find(unit_columns.begin(), unit_columns.end(), name);
    if (name == "t_s")
      sources.push_back({From::time, 0});
    else if (name == "x_m")
      sources.push_back({From::position, 0});
    else if (name == "pa_pa")
      sources.push_back({From::pressure_a, 0});
    else if (name == "pb_pa")
      sources.push_back({From::pressure_b, 0});
    else if (at != unit_columns.end())
      sources.push_back({From::unit, static_cast<std::size_t>(at - unit_columns.begin())});
    else
      continue;  // a column this build's trace does not have
    kept.push_back(name);
  }
  Trace trace(kept);
  trace.reserve_rows(
      static_cast<std::size_t>(std::llround(scenario.run.duration_s / scenario.run.period_s)));
  std::vector<double> signals, row(kept.size());
  signals.reserve(unit_columns.size());
  run_periods(scenario, rig, [&](const SimUnit& u) {
    const auto& s = rig.axis.state();
    signals.clear();
    append_unit_signals(u.snapshot(), signals);
    for (std::size_t c = 0; c < sources.size(); ++c) {
      switch (sources[c].from) {
        case From::time:
          row[c] = s.time_s;
          break;
        case From::position:
          row[c] = s.x_m;
          break;
        case From::pressure_a:
          row[c] = s.pa_pa;
          break;
        case From::pressure_b:
          row[c] = s.pb_pa;
          break;
        case From::unit:
          row[c] = signals[sources[c].unit_index];
          break;
      }
    }
    trace.add_row(row);
  });
  return measure_run(scenario, rig, trace).to_json();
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
