#include "plant/axis_params_check.hpp"

#include <cmath>

namespace servopneu::plant {

namespace {
bool positive(double value) {
  return std::isfinite(value) && value > 0.0;
}
bool non_negative(double value) {
  return std::isfinite(value) && value >= 0.0;
}
}  // namespace

std::string axis_params_error(const AxisParams& p) {
  const CylinderParams& c = p.cylinder;
  if (!positive(c.bore_m)) return "cylinder.bore_m must be > 0";
  if (c.kind == CylinderKind::single_rod && !(non_negative(c.rod_m) && c.rod_m < c.bore_m)) {
    return "cylinder.rod_m must be >= 0 and smaller than the bore";
  }
  if (!positive(c.stroke_m)) return "cylinder.stroke_m must be > 0";
  if (!non_negative(c.dead_volume_a_m3) || !non_negative(c.dead_volume_b_m3)) {
    return "cylinder.dead_volume_*_m3 must be >= 0";
  }
  if (!positive(c.moving_mass_kg) || !non_negative(p.load.payload_kg)) {
    return "cylinder.moving_mass_kg must be > 0 and load.payload_kg >= 0";
  }
  if (!positive(c.end_stop_stiffness_n_per_m) || !non_negative(c.end_stop_damping_n_s_per_m)) {
    return "cylinder.end_stop_stiffness_n_per_m must be > 0, the damping >= 0";
  }
  if (!std::isfinite(p.load.inclination_deg) || !std::isfinite(p.load.spring_n_per_m) ||
      !std::isfinite(p.load.spring_preload_n) || !non_negative(p.load.viscous_load_n_s_per_m)) {
    return "load: inclination, spring and damping must be finite (damping >= 0)";
  }
  for (const auto& [t, f] : p.load.external_force_n) {
    if (!std::isfinite(t) || !std::isfinite(f)) return "load.external_force_n: non-finite point";
  }
  const GasParams& g = p.gas;
  if (!positive(g.atmospheric_pressure_pa) || !(g.supply_pressure_pa > g.atmospheric_pressure_pa)) {
    return "gas.supply_pressure_pa must exceed gas.atmospheric_pressure_pa > 0";
  }
  if (!positive(g.temperature_k)) return "gas.temperature_k must be > 0";
  if (!positive(g.alpha_in) || !positive(g.alpha_out) || !positive(g.alpha)) {
    return "gas.alpha_* must be > 0";
  }
  const ProportionalValveParams& v = p.valve.proportional;
  if (!non_negative(v.sonic_conductance_max_m3_per_s_pa) ||
      !non_negative(v.leakage_conductance_m3_per_s_pa)) {
    return "valve.proportional conductances must be >= 0";
  }
  if (!(v.critical_ratio >= 0.0 && v.critical_ratio < 1.0)) {
    return "valve.proportional.critical_ratio must be in [0, 1)";
  }
  if (!positive(v.natural_frequency_hz) || !non_negative(v.damping_ratio)) {
    return "valve.proportional spool: natural frequency > 0, damping >= 0";
  }
  if (!(v.overlap >= 0.0 && v.overlap < 0.5))
    return "valve.proportional.overlap must be in [0, 0.5)";
  const OnOffValveParams& o = p.valve.onoff;
  if (!non_negative(o.sonic_conductance_m3_per_s_pa) ||
      !(o.critical_ratio >= 0.0 && o.critical_ratio < 1.0) || !non_negative(o.switching_delay_s) ||
      !non_negative(o.rise_time_s)) {
    return "valve.onoff: conductance, delay, rise >= 0 and critical ratio in [0, 1)";
  }
  const FrictionParams& f = p.friction;
  if (!non_negative(f.static_n) || !non_negative(f.coulomb_n) ||
      !non_negative(f.viscous_n_s_per_m) || !positive(f.stribeck_m_per_s) ||
      !positive(f.bristle_stiffness_n_per_m) || !non_negative(f.bristle_damping_n_s_per_m) ||
      !positive(f.karnopp_stick_band_m_per_s)) {
    return "friction: forces and damping >= 0, Stribeck speed, bristle stiffness, band > 0";
  }
  if (f.model == FrictionModel::lugre && !(f.coulomb_n > 0.0 || f.static_n > 0.0)) {
    return "friction: LuGre needs a Coulomb or static force > 0 (g(v) divides)";
  }
  if (!positive(p.integrator.fast_step_s) || !positive(p.integrator.reference_tolerance) ||
      !positive(p.integrator.reference_max_step_s) || !positive(p.integrator.long_step_tolerance)) {
    return "integrator: steps and tolerances must be > 0";
  }
  const SensorParams& s = p.sensor;
  if (!positive(s.incremental_resolution_m) || !positive(s.absolute_resolution_m) ||
      !positive(s.fine_resolution_m) || !non_negative(s.absolute_latency_s) ||
      !non_negative(s.position_noise_m) || !non_negative(s.pressure_noise_pa) || s.ssi_bits < 1 ||
      s.ssi_bits > 30) {
    return "sensor: resolutions > 0, latency and noise >= 0, ssi_bits 1..30";
  }
  return {};
}

}  // namespace servopneu::plant
