#pragma once
// Sliding surface of the thesis (thesis 1a, fig. 5; docs/control.md "Surface").
//   one line : s = e + lambda * e'
//   two lines: |e| >  e_k : s = e + lambda2 * e'   (steep line, far from the target)
//              |e| <= e_k : s = e + lambda1 * e'   (shallow line, near the target)
// The thesis writes e > e_k; |e| is this project's reading, so that moves in both
// directions see the same law. s has the unit of e (metres).
#include <cmath>
#include <cstdint>

namespace servopneu::fw::control {

enum class SurfaceKind : std::uint8_t { one_line, two_lines };

template <typename Real = float>
struct SurfaceParams {
  SurfaceKind kind = SurfaceKind::two_lines;
  // Defaults: dsnu25 starting points found on the physics twin (docs/control.md).
  Real lambda_s = Real(0.06);        // one line: time constant of e along the line
  Real lambda1_near_s = Real(0.16);  // two lines, |e| <= e_k (shallow, precise)
  Real lambda2_far_s = Real(0.05);   // two lines, |e| >  e_k (steep, fast)
  Real e_k_m = Real(0.0005);         // switch-over error between the two lines
};

template <typename Real>
constexpr bool valid(const SurfaceParams<Real>& p) {
  const bool one_ok = p.lambda_s > Real(0) && p.lambda_s < Real(10);
  const bool two_ok = p.lambda1_near_s > Real(0) && p.lambda1_near_s < Real(10) &&
                      p.lambda2_far_s > Real(0) && p.lambda2_far_s < Real(10) &&
                      p.e_k_m >= Real(0) && p.e_k_m < Real(10);
  switch (p.kind) {
    case SurfaceKind::one_line:
      return one_ok;
    case SurfaceKind::two_lines:
      return two_ok;
  }
  return false;
}

// The lambda in force for this error (exposed for logging and phase-plane plots).
template <typename Real>
Real surface_lambda_s(const SurfaceParams<Real>& p, Real e_m) {
  if (p.kind == SurfaceKind::one_line) return p.lambda_s;
  return std::fabs(e_m) > p.e_k_m ? p.lambda2_far_s : p.lambda1_near_s;
}

template <typename Real>
Real surface(const SurfaceParams<Real>& p, Real e_m, Real e_dot_m_s) {
  return e_m + surface_lambda_s(p, e_m) * e_dot_m_s;
}

}  // namespace servopneu::fw::control
