#include "sim/unit_setup.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/scenario_error.hpp"

namespace servopneu::sim {

namespace {

fw::PositionSensorKind firmware_sensor_kind(plant::PositionSensorKind kind) {
  switch (kind) {
    case plant::PositionSensorKind::incremental:
      return fw::PositionSensorKind::incremental;
    case plant::PositionSensorKind::absolute_ssi:
      return fw::PositionSensorKind::absolute_ssi;
    case plant::PositionSensorKind::fine_incremental:
      return fw::PositionSensorKind::fine_incremental;
  }
  return fw::PositionSensorKind::incremental;
}

fw::motion::DemandKind firmware_demand_kind(DemandKind kind) {
  switch (kind) {
    case DemandKind::step:
    case DemandKind::sequence:
      return fw::motion::DemandKind::step;
    case DemandKind::trapezoid:
      return fw::motion::DemandKind::trapezoid;
    case DemandKind::jerk_limited:
      return fw::motion::DemandKind::scurve;
    case DemandKind::sine:
      return fw::motion::DemandKind::sine;
  }
  return fw::motion::DemandKind::step;
}

std::uint32_t to_nm(double m) {
  return static_cast<std::uint32_t>(std::llround(m * 1e9));
}
std::uint32_t to_um(double m) {
  return static_cast<std::uint32_t>(std::llround(m * 1e6));
}
std::uint16_t to_ms(double s) {
  return static_cast<std::uint16_t>(std::llround(s * 1e3));
}

// The unit as the scenario configures it: its parameters through the unit's own range
// checks (a rejected set is a scenario error, not a silent default).
// Why the unit refused a parameter set: the first row out of its range, else the law's
// own rules that span several parameters.
std::string refusal(const std::string& source, const UnitParameters& params) {
  for (const auto& row : fw::unit::kParameterTable<float>) {
    const double value = row.get(params);
    if (!fw::unit::value_in_range(row, value))
      return source + ": the unit refused [controller] " + row.name + " = " +
             std::to_string(value) + " (allowed " + std::to_string(row.min) + " to " +
             std::to_string(row.max) + " " + row.unit + ")";
  }
  for (std::size_t i = 0; i < fw::control::kLawKindCount; ++i) {
    const auto kind = static_cast<fw::control::LawKind>(i);
    if (!fw::control::valid(params.law, kind))
      return source + ": the unit refused the parameters of law " + fw::control::law_name(kind) +
             ": they break the law's own rules (docs/control.md, e.g. s_k1 < s_k2, u0 < u_max)";
  }
  return source + ": the unit refused the [controller] parameters (limits or SSI range)";
}

}  // namespace

void configure_unit(const Scenario& scenario, SimUnit& unit) {
  UnitParameters params = scenario.controller.unit;
  params.unit.sensor = firmware_sensor_kind(scenario.axis.sensor.kind);
  params.unit.cycle_us = static_cast<std::uint32_t>(std::llround(scenario.run.period_s * 1e6));
  // The run steps the unit at run.period_s: the only cycle_time it may honour.
  if (!unit.set_tick_period_us(params.unit.cycle_us)) {
    throw ScenarioError(scenario.source +
                        ": run.period_s = " + std::to_string(scenario.run.period_s) +
                        " s is not a cycle time the unit accepts (100 to 100000 us)");
  }
  params.motion.kind = firmware_demand_kind(scenario.demand.kind);
  if (!unit.set_parameters(params)) throw ScenarioError(refusal(scenario.source, params));
  fw::unit::PlcObjects plc = unit.plc();
  plc.profile_velocity_um_s = to_um(scenario.demand.velocity_m_s);
  plc.profile_acceleration_um_s2 = to_um(scenario.demand.acceleration_m_s2);
  plc.profile_deceleration_um_s2 = to_um(scenario.demand.acceleration_m_s2);
  plc.position_window_nm = to_nm(scenario.controller.position_window_m);
  plc.position_window_time_ms = to_ms(scenario.controller.position_window_time_s);
  plc.following_error_window_nm = to_nm(scenario.controller.following_error_window_m);
  plc.following_error_timeout_ms = to_ms(scenario.controller.following_error_timeout_s);
  unit.set_plc(plc);
}

}  // namespace servopneu::sim
