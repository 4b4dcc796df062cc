#include "sim/unit_setup.hpp"

#include <cmath>
#include <stdexcept>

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
}  // namespace

void configure_unit(const Scenario& scenario, SimUnit& unit) {
  UnitParameters params = scenario.controller.unit;
  params.unit.sensor = firmware_sensor_kind(scenario.axis.sensor.kind);
  params.unit.cycle_us = static_cast<std::uint32_t>(std::llround(scenario.run.period_s * 1e6));
  params.motion.kind = firmware_demand_kind(scenario.demand.kind);
  if (!unit.set_parameters(params))
    throw std::runtime_error(scenario.source +
                             ": the unit refused the [controller] parameters (range check)");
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
