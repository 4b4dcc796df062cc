#pragma once
// Fuzzy PD (+ integral) controller, zero-order Sugeno (Mamdani with singleton outputs
// and weighted-average defuzzification): 7 triangular sets on each of e and e', a 7x7
// rule base, 7 output singletons.
//   en = clamp(e / e_scale), den = clamp(e' / de_scale)        (normalized to [-1, 1])
//   mu_i(en), mu_j(den): triangles peaking at centre k, feet at the neighbour centres
//   u_f = sum_ij mu_i(en) * mu_j(den) * out[rule[i][j]]        (product t-norm; the
//         memberships of a triangular partition sum to 1, so no division)
//   u   = u_scale * u_f + integral(ki * e)     (clamped, only while |e| < e_scale)
// Labels 0..6 = NB NM NS ZE PS PM PB. The default rule base is the MacVicar-Whelan
// table rule[i][j] = clamp(i + j - 3, 0, 6): the output grows with e and with e' and is
// odd-symmetric, so the controller is a PD whose gain shape comes from the output
// singletons (small steps near zero for a soft landing, large ones far away).
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

inline constexpr std::size_t kFuzzySets = 7;
using FuzzyRuleTable = std::array<std::array<std::uint8_t, kFuzzySets>, kFuzzySets>;

constexpr FuzzyRuleTable macvicar_whelan_rules() {
  FuzzyRuleTable r{};
  for (std::size_t i = 0; i < kFuzzySets; ++i)
    for (std::size_t j = 0; j < kFuzzySets; ++j) {
      const int k = static_cast<int>(i + j) - 3;
      r[i][j] = static_cast<std::uint8_t>(k < 0 ? 0 : (k > 6 ? 6 : k));
    }
  return r;
}

template <typename Real = float>
struct FuzzyPdParams {
  // dsnu25 starting points found on the physics twin (docs/control.md).
  Real e_scale_m = Real(0.042);    // |e| mapped to the outermost set (PB/NB)
  Real de_scale_m_s = Real(1.05);  // |e'| mapped to the outermost set
  // Set centres on the normalized universe [-1, 1], strictly increasing, used for both
  // inputs; the ends act as shoulders (full membership beyond them).
  std::array<Real, kFuzzySets> centers{Real(-1),    Real(-2) / 3, Real(-1) / 3, Real(0),
                                       Real(1) / 3, Real(2) / 3,  Real(1)};
  // Output singletons for NB..PB, in [-1, 1], non-decreasing.
  std::array<Real, kFuzzySets> outputs{Real(-1),   Real(-0.55), Real(-0.25), Real(0),
                                       Real(0.25), Real(0.55),  Real(1)};
  FuzzyRuleTable rules = macvicar_whelan_rules();  // rules[e set][e' set] = output label
  Real u_scale = Real(0.29);                       // output gain
  Real ki_per_m_s = Real(2.7);      // integral on e outside the fuzzy part; 0 = pure PD
  Real integral_limit = Real(0.2);  // |integral term| bound, in u
};

template <typename Real>
constexpr bool valid(const FuzzyPdParams<Real>& p) {
  if (!(p.e_scale_m > Real(0) && p.e_scale_m < Real(10) && p.de_scale_m_s > Real(0) &&
        p.de_scale_m_s < Real(100) && p.u_scale > Real(0) && p.u_scale <= Real(10) &&
        p.ki_per_m_s >= Real(0) && p.ki_per_m_s < Real(1e6) && p.integral_limit >= Real(0) &&
        p.integral_limit <= Real(1)))
    return false;
  for (std::size_t k = 0; k < kFuzzySets; ++k) {
    if (!(p.centers[k] >= Real(-1) && p.centers[k] <= Real(1))) return false;
    if (k > 0 && !(p.centers[k] > p.centers[k - 1])) return false;
    if (!(p.outputs[k] >= Real(-1) && p.outputs[k] <= Real(1))) return false;
    if (k > 0 && !(p.outputs[k] >= p.outputs[k - 1])) return false;
    for (std::size_t j = 0; j < kFuzzySets; ++j)
      if (p.rules[k][j] >= kFuzzySets) return false;
  }
  return true;
}

// The (at most two) sets an input belongs to, and its membership of the lower one.
template <typename Real>
struct FuzzyActivation {
  std::size_t lower = 0;  // the input lies between centers[lower] and centers[lower + 1]
  Real mu_lower = 1;      // membership of set `lower`; set lower + 1 gets 1 - mu_lower
};

template <typename Real>
FuzzyActivation<Real> fuzzify(const std::array<Real, kFuzzySets>& c, Real x) {
  if (!(x > c[0])) return {0, Real(1)};                          // left shoulder (and NaN)
  if (x >= c[kFuzzySets - 1]) return {kFuzzySets - 2, Real(0)};  // right shoulder
  std::size_t k = 0;
  while (x > c[k + 1]) ++k;
  return {k, (c[k + 1] - x) / (c[k + 1] - c[k])};
}

// An unchecked rule table (valid() not called) must not index out of bounds.
constexpr std::size_t rule_label(std::uint8_t r) {
  return r < kFuzzySets ? r : kFuzzySets - 1;
}

// The fuzzy part alone, u_f in [-1, 1] (before u_scale), for the normalized inputs.
template <typename Real>
Real fuzzy_pd_surface(const FuzzyPdParams<Real>& p, Real en, Real den) {
  const FuzzyActivation<Real> a = fuzzify(p.centers, en);
  const FuzzyActivation<Real> b = fuzzify(p.centers, den);
  const Real mu_e[2] = {a.mu_lower, Real(1) - a.mu_lower};
  const Real mu_de[2] = {b.mu_lower, Real(1) - b.mu_lower};
  Real u = 0;
  for (std::size_t i = 0; i < 2; ++i)
    for (std::size_t j = 0; j < 2; ++j)
      u += mu_e[i] * mu_de[j] * p.outputs[rule_label(p.rules[a.lower + i][b.lower + j])];
  return u;
}

template <typename Real = float>
class FuzzyPd {
 public:
  using Params = FuzzyPdParams<Real>;

  FuzzyPd() = default;
  explicit FuzzyPd(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  Real integral() const { return integral_; }

  void reset() { integral_ = 0; }

  Real update(const ControlInput<Real>& in) {
    if (!finite_input(in)) return Real(0);
    const Params& p = params_;
    const Real en = clamp(in.e_m / p.e_scale_m, Real(-1), Real(1));
    const Real den = clamp(in.e_dot_m_s / p.de_scale_m_s, Real(-1), Real(1));
    const Real u_raw = p.u_scale * fuzzy_pd_surface(p, en, den) + integral_;
    const Real u = valve_command(u_raw);
    // Integral separation: integrate only while e is inside the universe (|en| < 1), so
    // that a long move does not wind it up; clamping anti-windup: hold it while the
    // output is limited the same way.
    const Real di = p.ki_per_m_s * in.e_m * in.dt_s;
    const bool held = (u_raw >= Real(1) && di > 0) || (u_raw <= Real(-1) && di < 0);
    if (!held && std::fabs(en) < Real(1)) integral_ += di;
    integral_ = clamp(integral_, -p.integral_limit, p.integral_limit);
    return u;
  }

 private:
  Params params_{};
  Real integral_ = 0;
};

}  // namespace servopneu::fw::control
