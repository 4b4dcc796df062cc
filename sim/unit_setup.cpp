#include "sim/unit_setup.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "firmware/unit/parameters/parameter_objects.hpp"
#include "plant/axis_params.hpp"
#include "sim/object_docs.hpp"
#include "sim/scenario_error.hpp"
#include "sim/sensor_readout.hpp"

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

// The keys of a rule that spans several parameters: each row the scenario moved from its
// default whose default alone makes the law's rules hold again (e.g. lag_start set above
// lag_stop's default names lag_start). Empty when no single row does.
std::string rule_culprits(const UnitParameters& params, fw::control::LawKind kind) {
  std::string keys;
  for (std::size_t k = 0; k < fw::unit::kParameterTable<float>.size(); ++k) {
    const auto& row = fw::unit::kParameterTable<float>[k];
    const fw::dictionary::ObjectInfo object = fw::unit::parameter_object<float>(k);
    const double value = row.get(params);
    if (value == object.default_value) continue;
    UnitParameters trial = params;
    row.set(trial, object.default_value);
    if (!fw::control::valid(trial.law, kind)) continue;
    keys += std::string(keys.empty() ? "; they hold again with any one of these at its default: "
                                     : ", ") +
            "controller." + row.name + " = " + object_value_text(value, object.type) +
            " (default " + object_value_text(object.default_value, object.type) + ")";
  }
  return keys;
}

// The unit as the scenario configures it: its parameters through the unit's own range
// checks (a rejected set is a scenario error, not a silent default).
// Why the unit refused a parameter set: the first row out of its range, else the law's
// own rules that span several parameters.
std::string refusal(const std::string& source, const UnitParameters& params) {
  for (std::size_t k = 0; k < fw::unit::kParameterTable<float>.size(); ++k) {
    const auto& row = fw::unit::kParameterTable<float>[k];
    const auto type = fw::unit::parameter_object<float>(k).type;
    const double value = row.get(params);
    if (!fw::unit::value_in_range(row, value))
      return source + ": the unit refused controller." + row.name + " = " +
             object_value_text(value, type) + " (allowed " + object_value_text(row.min, type) +
             " to " + object_value_text(row.max, type) + " " + row.unit + ")";
  }
  for (std::size_t i = 0; i < fw::control::kLawKindCount; ++i) {
    const auto kind = static_cast<fw::control::LawKind>(i);
    // A sliding mode law by its configuration's name (smc_fig13), as the scenario names it.
    const char* name = fw::control::choice_name({kind, params.law.smc_configuration});
    if (!fw::control::valid(params.law, kind))
      return source + ": the unit refused the parameters of law " + name +
             ": they break the law's own rules (docs/control.md, e.g. s_k1 < s_k2, u0 < u_max)" +
             rule_culprits(params, kind);
  }
  return source + ": the unit refused the [controller] parameters (limits or SSI range)";
}

// The unit's axis model (the product law schedules on it) as the data sheet gives it, until
// commissioning measures it: the data of the scenario's preset (geometry, moving mass,
// valve), the payload and the supply the scenario states; and the product law's count of
// its sensor; the load it carries (spring, inclination) as the scenario states it. Never the
// twin's overridden parameters (friction, another valve): those are
// what the law must withstand. A row the scenario sets itself (any value other than the
// firmware default) stays, and so does an identified model (axis_model.identified = 1).
void fill_nominal_model(const Scenario& scenario, UnitParameters& params) {
  plant::AxisParams nominal;
  if (!plant::axis_preset(scenario.axis.preset, nominal)) return;
  const fw::control::ProductSmcParams<float> defaults{};
  const auto fill = [](float& field, float default_value, double value) {
    if (field == default_value) field = static_cast<float>(value);
  };
  auto& law = params.law.product_smc;
  fill(law.endgame.count_m, defaults.endgame.count_m,
       SensorReadout::resolution_of(scenario.axis.sensor));
  // The incremental encoders count floor(x/count), the SSI transducer rounds.
  fill(law.endgame.reading_offset_counts, defaults.endgame.reading_offset_counts,
       scenario.axis.sensor.kind == plant::PositionSensorKind::absolute_ssi ? 0.0 : 0.5);
  // The load the unit is told (a spring, the inclination), as the payload is told: the
  // scenario's nominal values; a row the scenario sets itself stays.
  // A spring the scenario tells otherwise (axis.spring_told_n_per_m, 0: none) is the
  // robustness case, as axis.payload_told_kg is for the payload.
  const auto& load = scenario.axis.load;
  const bool told_of_no_spring = scenario.spring_told_n_per_m == 0;
  fill(law.load.spring_n_per_m, defaults.load.spring_n_per_m,
       scenario.spring_told_n_per_m < 0 ? load.spring_n_per_m : scenario.spring_told_n_per_m);
  fill(law.load.spring_rest_position_m, defaults.load.spring_rest_position_m,
       told_of_no_spring ? 0.0 : load.spring_rest_position_m);
  fill(law.load.spring_preload_n, defaults.load.spring_preload_n,
       told_of_no_spring ? 0.0 : load.spring_preload_n);
  fill(law.load.inclination_deg, defaults.load.inclination_deg, load.inclination_deg);
  if (params.axis_model.identified != 0) return;
  auto& m = params.axis_model.model;
  const fw::unit::AxisModelParams<float> model_defaults{};
  const auto& d = model_defaults.model;
  fill(m.bore_m, d.bore_m, nominal.cylinder.bore_m);
  fill(m.rod_m, d.rod_m,
       nominal.cylinder.kind == plant::CylinderKind::rodless ? 0.0 : nominal.cylinder.rod_m);
  fill(m.stroke_m, d.stroke_m, nominal.cylinder.stroke_m);
  fill(m.dead_volume_a_m3, d.dead_volume_a_m3, nominal.cylinder.dead_volume_a_m3);
  fill(m.dead_volume_b_m3, d.dead_volume_b_m3, nominal.cylinder.dead_volume_b_m3);
  fill(m.moving_mass_kg, d.moving_mass_kg,
       nominal.cylinder.moving_mass_kg + (scenario.payload_told_kg < 0
                                              ? scenario.axis.load.payload_kg
                                              : scenario.payload_told_kg));
  fill(m.supply_pa, d.supply_pa, scenario.axis.gas.supply_pressure_pa);
  fill(m.atmospheric_pa, d.atmospheric_pa, scenario.axis.gas.atmospheric_pressure_pa);
  // The valve the unit drives: the proportional valve's data, or one on/off valve's (each
  // flow path is one 2/2 valve, fully open in a pulse).
  const bool onoff = params.actuator.kind == fw::drivers::ActuatorKind::onoff;
  fill(m.valve_conductance_m3_per_s_pa, d.valve_conductance_m3_per_s_pa,
       onoff ? nominal.valve.onoff.sonic_conductance_m3_per_s_pa
             : nominal.valve.proportional.sonic_conductance_max_m3_per_s_pa);
  fill(m.valve_critical_ratio, d.valve_critical_ratio,
       onoff ? nominal.valve.onoff.critical_ratio : nominal.valve.proportional.critical_ratio);
  fill(m.valve_overlap, d.valve_overlap, nominal.valve.proportional.overlap);
  fill(m.friction_n, d.friction_n, nominal.friction.coulomb_n);
  fill(m.static_friction_n, d.static_friction_n, nominal.friction.static_n);
}

// The unit drives the actuator its parameters name (controller.actuator_kind): the DAC of
// a proportional valve or the pulses of four on/off valves. On a twin fitted with the other
// kind the unit's output would reach no valve (the twin reads only its own kind's input).
void check_actuator(const Scenario& scenario, const UnitParameters& params) {
  const bool unit_onoff = params.actuator.kind == fw::drivers::ActuatorKind::onoff;
  const bool twin_onoff = scenario.axis.valve.kind == plant::ActuatorKind::onoff;
  if (unit_onoff == twin_onoff) return;
  throw ScenarioError(scenario.source + ": valve.kind = \"" +
                      (twin_onoff ? "onoff" : "proportional") + "\" (the twin's " +
                      (twin_onoff ? "four on/off valves" : "proportional valve") +
                      ") but controller.actuator_kind = " +
                      (unit_onoff ? "1 (the unit pulses on/off valves)"
                                  : "0 (the unit drives a proportional valve)") +
                      ": the unit must drive the valve the twin "
                      "has; set controller.actuator_kind = " +
                      (twin_onoff ? "1" : "0") + " or valve.kind = \"" +
                      (twin_onoff ? "proportional" : "onoff") + "\"");
}

}  // namespace

void configure_unit(const Scenario& scenario, SimUnit& unit) {
  UnitParameters params = scenario.controller.unit;
  check_actuator(scenario, params);
  params.unit.sensor = firmware_sensor_kind(scenario.axis.sensor.kind);
  params.unit.cycle_us = static_cast<std::uint32_t>(std::llround(scenario.run.period_s * 1e6));
  // The run steps the unit at run.period_s: the only cycle_time it may honour.
  if (!unit.set_tick_period_us(params.unit.cycle_us)) {
    throw ScenarioError(scenario.source +
                        ": run.period_s = " + std::to_string(scenario.run.period_s) +
                        " s is not a cycle time the unit accepts (100 to 100000 us)");
  }
  params.motion.kind = firmware_demand_kind(scenario.demand.kind);
  fill_nominal_model(scenario, params);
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
