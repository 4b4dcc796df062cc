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
//
// Variants (AccelCorrectionVariant, the smc.accel.variant object):
//   literal         the table above, as the thesis writes it (every thesis figure).
//   release_at_rest the table's u = 0 regions apply only while the piston moves
//                   (|v| >= rest_speed); at rest the command is u_b. Why: at rest the
//                   estimated e'' is exactly 0, and the literal table maps e'' = 0 to
//                   u = 0 on the side -s_a < s < 0 (and at s == 0), which is where a
//                   piston that overshot the target stops; nothing then ever moves it
//                   again, and it parks up to s_a off target (10 counts with the default
//                   s_a on the 0.01 mm encoder). A piston at rest has no acceleration
//                   carrying it towards the line, so the reaching law's command stands.
#include <cmath>
#include <cstdint>

namespace servopneu::fw::control {

enum class AccelCorrectionVariant : std::uint8_t {
  literal,          // the thesis's truth table
  release_at_rest,  // its u = 0 regions only while |v| >= rest_speed
};

template <typename Real = float>
struct AccelCorrectionParams {
  bool enabled = false;
  Real s_a_m = Real(0.0001);  // half-width of the acceleration-correction layer
  AccelCorrectionVariant variant = AccelCorrectionVariant::literal;
  // release_at_rest: the piston counts as at rest below this estimated speed. The
  // estimators return exactly 0 once the count has not changed for a while; 0.5 mm/s is
  // below one count (10 um) in 20 ms, so it only separates "stopped" from "moving".
  Real rest_speed_m_s = Real(0.0005);
};

template <typename Real>
constexpr bool valid(const AccelCorrectionParams<Real>& p) {
  if (!p.enabled) return true;
  const bool variant_ok = p.variant == AccelCorrectionVariant::literal ||
                          (p.variant == AccelCorrectionVariant::release_at_rest &&
                           p.rest_speed_m_s > Real(0) && p.rest_speed_m_s < Real(1));
  return p.s_a_m > Real(0) && p.s_a_m < Real(10) && variant_ok;
}

// v_m_s: the estimated piston speed (used by release_at_rest only).
template <typename Real>
Real accel_correct(const AccelCorrectionParams<Real>& p, Real s_m, Real e_ddot_m_s2, Real u_b,
                   Real v_m_s) {
  if (!p.enabled) return u_b;
  if (s_m >= p.s_a_m || s_m <= -p.s_a_m) return u_b;
  if (p.variant == AccelCorrectionVariant::release_at_rest &&
      !(std::fabs(v_m_s) >= p.rest_speed_m_s))
    return u_b;
  if (s_m > Real(0)) return e_ddot_m_s2 <= Real(0) ? u_b : Real(0);
  if (s_m < Real(0)) return e_ddot_m_s2 > Real(0) ? u_b : Real(0);
  return Real(0);  // s == 0
}

}  // namespace servopneu::fw::control
