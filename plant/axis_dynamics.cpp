#include "plant/axis_dynamics.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace servopneu::plant {

namespace {
OrificeFlowParams orifice_params(const AxisParams& p) {
  OrificeFlowParams o;
  o.model = p.valve.flow_model;
  o.critical_ratio = p.valve.kind == ActuatorKind::onoff ? p.valve.onoff.critical_ratio
                                                         : p.valve.proportional.critical_ratio;
  o.laminar_ratio = p.valve.proportional.laminar_ratio;
  o.temperature_k = p.gas.temperature_k;
  return o;
}
}  // namespace

AxisDynamics::AxisDynamics(const AxisParams& params)
    : actuator_(params.valve.kind),
      cylinder_(params.cylinder),
      load_(params.load, params.moving_mass_total_kg()),
      chamber_(params.gas),
      orifice_(orifice_params(params)),
      friction_(params.friction, params.moving_mass_total_kg()),
      proportional_(params.valve.proportional),
      onoff_(params.valve.onoff),
      mass_kg_(params.moving_mass_total_kg()),
      inv_mass_per_kg_(1.0 / params.moving_mass_total_kg()),
      supply_pa_(params.gas.supply_pressure_pa),
      supply_lost_at_s_(params.gas.supply_lost_at_s),
      tubing_swapped_(params.wiring.tubing_swapped),
      atm_pa_(params.gas.atmospheric_pressure_pa) {}

// Inline: evaluate calls it four times a step (4.6 % of a sweep's time as a call of its own).
inline ValvePathConductances AxisDynamics::conductances(double t_s, double spool) const {
  ValvePathConductances c = actuator_ == ActuatorKind::onoff ? onoff_.conductances(t_s)
                                                             : proportional_.conductances(spool);
  if (tubing_swapped_) {  // the valve's A paths feed chamber B and the B paths chamber A
    std::swap(c.supply_to_a_m3_per_s_pa, c.supply_to_b_m3_per_s_pa);
    std::swap(c.a_to_exhaust_m3_per_s_pa, c.b_to_exhaust_m3_per_s_pa);
  }
  return c;
}

template <bool kSlopes>
inline AxisDynamics::ChamberFlow AxisDynamics::chamber_flow(double c_from_supply,
                                                            double c_to_exhaust, double p_pa,
                                                            double supply_pa) const {
  ChamberFlow f;
  double from_supply = 0.0;
  double to_exhaust = 0.0;
  if constexpr (kSlopes) {
    const auto in = orifice_.mass_flow_with_slopes(c_from_supply, supply_pa, p_pa);
    const auto out = orifice_.mass_flow_with_slopes(c_to_exhaust, p_pa, atm_pa_);
    from_supply = in.mdot_kg_s;
    to_exhaust = out.mdot_kg_s;
    f.d_net_in_dp_kg_s_pa = in.d_dp2_kg_s_pa - out.d_dp1_kg_s_pa;
  } else {
    from_supply = orifice_.mass_flow_kg_s(c_from_supply, supply_pa, p_pa);
    to_exhaust = orifice_.mass_flow_kg_s(c_to_exhaust, p_pa, atm_pa_);
  }
  f.in_kg_s = std::max(from_supply, 0.0) + std::max(-to_exhaust, 0.0);
  f.out_kg_s = std::max(-from_supply, 0.0) + std::max(to_exhaust, 0.0);
  f.from_supply_kg_s = from_supply;
  return f;
}

template <bool kRates>
void AxisDynamics::evaluate(double t_s, const StateVector& s, StateVector& ds,
                            DynamicsDiagnostics* diagnostics, StateVector* rates) const {
  const double x = s[kX];
  const double v = s[kV];
  const double pa = std::max(s[kPa], kPressureFloorPa);
  const double pb = std::max(s[kPb], kPressureFloorPa);

  const ValvePathConductances c = conductances(t_s, s[kSpool]);
  const double supply_pa = t_s >= supply_lost_at_s_ ? atm_pa_ : supply_pa_;
  const auto flows = [&](double c_in, double c_out, double p) {
    return chamber_flow<kRates>(c_in, c_out, p, supply_pa);
  };
  const ChamberFlow flow_a = flows(c.supply_to_a_m3_per_s_pa, c.a_to_exhaust_m3_per_s_pa, pa);
  const ChamberFlow flow_b = flows(c.supply_to_b_m3_per_s_pa, c.b_to_exhaust_m3_per_s_pa, pb);

  const double va = cylinder_.volume_a_m3(x);
  const double vb = cylinder_.volume_b_m3(x);
  const double dva = cylinder_.area_a_m2() * v;
  const double dvb = -cylinder_.area_b_m2() * v;
  ds[kPa] = chamber_.pressure_rate_pa_s(pa, va, dva, flow_a.in_kg_s, flow_a.out_kg_s);
  ds[kPb] = chamber_.pressure_rate_pa_s(pb, vb, dvb, flow_b.in_kg_s, flow_b.out_kg_s);
  ds[kMassA] = flow_a.in_kg_s - flow_a.out_kg_s;
  ds[kMassB] = flow_b.in_kg_s - flow_b.out_kg_s;
  ds[kSupplyMass] = flow_a.from_supply_kg_s + flow_b.from_supply_kg_s;

  const double stop_n = cylinder_.end_stop_force_n(x, v);
  const double applied_n = pneumatic_force_n(pa, pb) + load_.total_n(t_s, x, v) + stop_n;
  const FrictionForce friction = friction_.evaluate(v, s[kBristle], applied_n, karnopp_phase_);
  const double accel = (applied_n - friction.force_n) * inv_mass_per_kg_;
  ds[kX] = v;
  ds[kV] = accel;
  ds[kBristle] = friction.bristle_rate_m_s;

  if (actuator_ == ActuatorKind::proportional) {
    ds[kSpool] = s[kSpoolRate];
    ds[kSpoolRate] = proportional_.spool_acceleration_per_s2(s[kSpool], s[kSpoolRate], u_n_);
  } else {
    ds[kSpool] = 0.0;
    ds[kSpoolRate] = 0.0;
  }

  if constexpr (kRates) {
    rates->fill(0.0);
    (*rates)[kBristle] = friction_.bristle_relaxation_per_s(v);
    (*rates)[kPa] = chamber_.pressure_relaxation_per_s(va, dva, flow_a.d_net_in_dp_kg_s_pa);
    (*rates)[kPb] = chamber_.pressure_relaxation_per_s(vb, dvb, flow_b.d_net_in_dp_kg_s_pa);
  }
  if (diagnostics != nullptr) {
    diagnostics->acceleration_m_s2 = accel;
    diagnostics->friction_force_n = friction.force_n;
    diagnostics->end_stop_force_n = stop_n;
    diagnostics->mdot_a_kg_s = ds[kMassA];
    diagnostics->mdot_b_kg_s = ds[kMassB];
    diagnostics->mdot_supply_kg_s = ds[kSupplyMass];
  }
}

template void AxisDynamics::evaluate<false>(double, const StateVector&, StateVector&,
                                            DynamicsDiagnostics*, StateVector*) const;
template void AxisDynamics::evaluate<true>(double, const StateVector&, StateVector&,
                                           DynamicsDiagnostics*, StateVector*) const;

void AxisDynamics::project(StateVector& s) const {
  if (s[kSpool] > 1.0) {
    s[kSpool] = 1.0;
    s[kSpoolRate] = std::min(s[kSpoolRate], 0.0);
  } else if (s[kSpool] < -1.0) {
    s[kSpool] = -1.0;
    s[kSpoolRate] = std::max(s[kSpoolRate], 0.0);
  }
  s[kPa] = std::max(s[kPa], kPressureFloorPa);
  s[kPb] = std::max(s[kPb], kPressureFloorPa);
  s[kMassA] = std::max(s[kMassA], 0.0);
  s[kMassB] = std::max(s[kMassB], 0.0);
}

}  // namespace servopneu::plant
