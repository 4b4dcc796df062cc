#pragma once
// Acceleration correction of thesis 3 (docs/control.md), the truth table on sign(e''):
//   |s| >= s_a                 : u_ba = u_b
//   0 <  s < s_a,  e'' <= 0    : u_ba = u_b
//   0 <  s < s_a,  e''  > 0    : u_ba = 0
//   s == 0                     : u_ba = 0
//   -s_a < s < 0,  e'' <= 0    : u_ba = 0
//   -s_a < s < 0,  e''  > 0    : u_ba = u_b
// Inside the layer the command is kept only while the error's acceleration does not
// already carry the trajectory towards the line; it brings back part of the third
// state (e'') that the two-dimensional phase plane leaves out.
#include <cmath>

namespace servopneu::fw::control {

template <typename Real = float>
struct AccelCorrectionParams {
  bool enabled = false;
  Real s_a_m = Real(0.0001);  // half-width of the acceleration-correction layer
};

template <typename Real>
constexpr bool valid(const AccelCorrectionParams<Real>& p) {
  return !p.enabled || (p.s_a_m > Real(0) && p.s_a_m < Real(10));
}

template <typename Real>
Real accel_correct(const AccelCorrectionParams<Real>& p, Real s_m, Real e_ddot_m_s2, Real u_b) {
  if (!p.enabled) return u_b;
  if (s_m >= p.s_a_m || s_m <= -p.s_a_m) return u_b;
  if (s_m > Real(0)) return e_ddot_m_s2 <= Real(0) ? u_b : Real(0);
  if (s_m < Real(0)) return e_ddot_m_s2 > Real(0) ? u_b : Real(0);
  return Real(0);  // s == 0
}

}  // namespace servopneu::fw::control
