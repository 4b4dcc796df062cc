#pragma once
// Small numeric helpers shared by every law: the conventions (sign(0) = 0, a NaN-safe
// clamp to the valve range) live here once so that all laws agree on them.
#include <cmath>

#include "firmware/control/control_input.hpp"

namespace servopneu::fw::control {

// sign(0) = 0, as the switching law needs (docs/control.md, "Reaching law").
template <typename Real>
constexpr Real sign(Real x) {
  return x > Real(0) ? Real(1) : (x < Real(0) ? Real(-1) : Real(0));
}

// |x| in a constexpr function (std::fabs is not constexpr in C++20).
template <typename Real>
constexpr Real magnitude(Real x) {
  return x < Real(0) ? -x : x;
}

template <typename Real>
constexpr Real clamp(Real x, Real lo, Real hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

// The last line of defence of every law: whatever happened inside, the valve gets a
// finite command in [-limit, limit]; a NaN becomes the closed centre.
template <typename Real>
Real valve_command(Real u, Real limit = Real(1)) {
  if (!std::isfinite(u)) return Real(0);
  return clamp(u, -limit, limit);
}

template <typename Real>
bool finite(Real x) {
  return std::isfinite(x);
}

// A tick whose inputs are not all finite must not reach an integrator or an
// adaptation law: one NaN there would poison the state for good.
template <typename Real>
bool finite_input(const ControlInput<Real>& in) {
  return finite(in.dt_s) && in.dt_s > Real(0) && finite(in.y_d_m) && finite(in.y_d_dot_m_s) &&
         finite(in.y_d_ddot_m_s2) && finite(in.y_m) && finite(in.v_m_s) && finite(in.a_m_s2) &&
         finite(in.e_m) && finite(in.e_dot_m_s) && finite(in.e_ddot_m_s2) &&
         (!in.has_pressures || (finite(in.pa_pa) && finite(in.pb_pa)));
}

// Valve dead-zone (spool overlap) compensation: adds dead_zone in the direction of u,
// blended linearly over |u| < band so that the map stays continuous through 0 (a jump
// at u = 0 would make the valve chatter around the target).
template <typename Real>
Real dead_zone_compensate(Real u, Real dead_zone, Real band) {
  if (dead_zone <= Real(0)) return u;
  if (band <= Real(0)) return u + dead_zone * sign(u);
  return u + dead_zone * clamp(u / band, Real(-1), Real(1));
}

// First-order low-pass, discretized exactly for a held input (a = exp(-dt/tau)).
template <typename Real>
Real lowpass_step(Real previous, Real input, Real dt_s, Real tau_s) {
  if (tau_s <= Real(0)) return input;
  const Real a = std::exp(-dt_s / tau_s);
  return a * previous + (Real(1) - a) * input;
}

}  // namespace servopneu::fw::control
