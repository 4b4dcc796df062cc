#pragma once
// The chambers in steady motion: at a constant speed v with the valve opened o (beyond the
// overlap) the pressures no longer change, so each chamber's mass flow only follows its
// volume's growth, and the pressure force holds the load and the friction. With the ISO
// 6358 flows of the axis model (conductance C, critical ratio b) and K_v = v/o, per
// direction (+: supply -> A, B -> exhaust):
//   fed chamber:       C rho0 p_s phi(p/p_s) = (n/k_in)  p A K_v / (R T)
//   exhausting one:    C rho0 p   phi(p0/p)  = (n/k_out) p A K_v / (R T)
// (n the model's polytropic index of the p dV/dt term; a charging chamber's inflow is
// adiabatic, k_in = 1.4, an exhausting one's isothermal, k_out = 1: Richer and Hurmuzlu,
// "A high performance pneumatic force actuator system", 2000). Both pressures follow from
// K_v and C alone, at any speed of the line; the force balance then ties C to the
// friction: the steady pressure force per direction is F_load + F_f (+) and F_load - F_f
// (-), so their difference is twice the friction F_f and the load cancels.
//
// The commissioning routine measures K_v per direction (the velocity runs' steady speed per
// command) and the friction; from them it gets the valve's conductance (the model's
// linearization with both chambers at mid-pressure would put it about a third low) and the
// pressures the chambers rest at after a move in either direction (the air spring a
// response starts from, and so the mass from its natural frequency without pressure
// sensors). No heap, bounded work (a fixed bisection).
#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::commissioning {

inline constexpr double kChargingIndex = 1.4;     // adiabatic inflow
inline constexpr double kDischargingIndex = 1.0;  // isothermal outflow

template <typename Real>
struct SteadyPressures {
  bool valid = false;
  Real pa_pa = 0;
  Real pb_pa = 0;
};

namespace detail {

// The ratio r = p/p_s of a fed chamber whose inflow per pressure is h: phi(r)/r = h (phi
// the ISO 6358 function, falling in r; 0 when no ratio gives it).
template <typename Real>
Real fed_ratio(Real h, Real b) {
  if (!(h > 0)) return Real(0);
  if (Real(1) / h <= b) return Real(1) / h;  // choked: phi = 1
  // sqrt(1 - x^2) = h (b + (1 - b) x) with r = b + (1 - b) x, x in [0, 1].
  const Real c = Real(1) - b;
  const Real qa = Real(1) + h * h * c * c;
  const Real qb = h * h * b * c;
  const Real qc = h * h * b * b - Real(1);
  const Real disc = qb * qb - qa * qc;
  if (disc < 0) return Real(0);
  const Real x = (-qb + std::sqrt(disc)) / qa;
  return x < 0 || x > 1 ? Real(0) : b + c * x;
}

// The ratio r = p0/p of an exhausting chamber whose flow needs phi(r) = y (0 when y >= 1:
// more than it passes choked).
template <typename Real>
Real exhaust_ratio(Real y, Real b) {
  if (!(y >= 0) || y >= 1) return Real(0);
  return b + (Real(1) - b) * std::sqrt(Real(1) - y * y);
}

}  // namespace detail

// The chambers' pressures in steady motion in direction `dir` (+1: A fed) at a speed per
// opening kv_m_s with the model's conductance `conductance`.
template <typename Real>
SteadyPressures<Real> steady_pressures(const control::PneumaticAxisModel<Real>& m, Real kv_m_s,
                                       int dir, Real conductance) {
  constexpr Real kGasConstant = Real(287);
  constexpr Real kReferenceDensity = Real(1.185);
  SteadyPressures<Real> out;
  if (!(kv_m_s > 0) || !(conductance > 0)) return out;
  const auto areas = control::piston_areas(m);
  // g: the flow per pressure and area the speed asks for, over what the valve gives.
  const Real g = kv_m_s / (kGasConstant * m.temperature_k * conductance * kReferenceDensity);
  const Real n = m.polytropic_index;
  const Real fed_area = dir > 0 ? areas.a_m2 : areas.b_m2;
  const Real exhaust_area = dir > 0 ? areas.b_m2 : areas.a_m2;
  const Real b = m.valve_critical_ratio;
  const Real r_fed = detail::fed_ratio(n / Real(kChargingIndex) * fed_area * g, b);
  const Real r_exhaust = detail::exhaust_ratio(n / Real(kDischargingIndex) * exhaust_area * g, b);
  if (!(r_fed > 0) || !(r_exhaust > 0)) return out;
  const Real fed = m.supply_pa * r_fed;
  const Real exhausting = m.atmospheric_pa / r_exhaust;
  out.pa_pa = dir > 0 ? fed : exhausting;
  out.pb_pa = dir > 0 ? exhausting : fed;
  out.valid = true;
  return out;
}

template <typename Real>
Real steady_force_n(const control::PneumaticAxisModel<Real>& m, const SteadyPressures<Real>& p) {
  return control::pressure_force_n(m, p.pa_pa, p.pb_pa);
}

// The conductance at which the steady pressure forces of the two directions (speeds per
// opening kv_pos and kv_neg) differ by twice friction_n; 0 when none in [1e-10, 1e-5]
// m^3/(s Pa) does. The difference grows with the conductance (the fed chamber nearer the
// supply, the exhausting one nearer the atmosphere), so a bisection on its logarithm finds it.
template <typename Real>
Real conductance_from_steady_motion(const control::PneumaticAxisModel<Real>& m, Real kv_pos,
                                    Real kv_neg, Real friction_n) {
  if (!(kv_pos > 0) || !(kv_neg > 0) || !(friction_n >= 0)) return Real(0);
  const auto difference = [&](Real c, Real& d) {
    const auto up = steady_pressures(m, kv_pos, 1, c);
    const auto down = steady_pressures(m, kv_neg, -1, c);
    if (!up.valid || !down.valid) return false;
    d = steady_force_n(m, up) - steady_force_n(m, down);
    return true;
  };
  Real lo = std::log(Real(1e-10)), hi = std::log(Real(1e-5));
  Real d = 0;
  if (!difference(std::exp(hi), d) || d < 2 * friction_n) return Real(0);
  for (int i = 0; i < 60; ++i) {
    const Real mid = (lo + hi) / 2;
    if (!difference(std::exp(mid), d) || d < 2 * friction_n)
      lo = mid;
    else
      hi = mid;
  }
  return std::exp(hi);
}

}  // namespace servopneu::fw::commissioning
