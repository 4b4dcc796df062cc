#pragma once
// Pulse Number Modified SMC, thesis 1b (docs/control.md). Outside the boundary layer,
// time is cut into periods of n(e) samples; in the first sample of every period the
// command is reversed (the opposite chamber is pressurized for one sample), in the other
// n(e) - 1 samples the normal law acts. The aim is that the exhausting chamber never
// falls towards atmosphere, which keeps the air spring stiff.
// The summary gives no formula for n(e): here it is a piecewise-linear table |e| -> n,
// clamped at both ends and rounded to the nearest integer (n >= 2).
// Interpretations (documented in docs/control.md): n is sampled at the start of each
// period and held for the whole period; leaving the region starts a new period (so the
// first sample in the region is a reversed one).
// Where it acts (PulseRegion, the smc.pulse.region object):
//   outside_boundary_layer  the thesis's region, |s| outside the reaching law's layer.
//   outside_s_p             |s| >= s_p, a width of its own. Why: the layers found for this
//                           valve are wide (0.17 m), so on every move of the stroke the
//                           trajectory stays inside them and the literal PNM never acts;
//                           this region lets it act with the reaching law unchanged.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

inline constexpr std::size_t kPulseTableMaxPoints = 8;

enum class PulseRegion : std::uint8_t {
  outside_boundary_layer,  // the thesis's: only outside the reaching law's layer
  outside_s_p,             // where |s| >= s_p
};

enum class PulseAmplitude : std::uint8_t {
  same_as_command,  // the reversed sample has |u_b| (the thesis's default reading)
  fixed,            // the reversed sample has `amplitude`
};

template <typename Real = float>
struct PulseNumberParams {
  bool enabled = false;
  std::uint8_t points = 3;  // used entries of the table, 1..kPulseTableMaxPoints
  // |e| breakpoints, strictly increasing, and the pulse number at each one.
  std::array<Real, kPulseTableMaxPoints> abs_e_m{Real(0.001), Real(0.01), Real(0.05)};
  std::array<std::uint16_t, kPulseTableMaxPoints> n{12, 8, 4};
  PulseAmplitude amplitude_kind = PulseAmplitude::same_as_command;
  Real amplitude = Real(1);  // used when amplitude_kind == fixed, (0, 1]
  PulseRegion region = PulseRegion::outside_boundary_layer;
  Real s_p_m = Real(0.01);  // outside_s_p: |s| from which the pulses act, (0, 10) m
};

template <typename Real>
constexpr bool valid(const PulseNumberParams<Real>& p) {
  if (!p.enabled) return true;
  if (p.points < 1 || p.points > kPulseTableMaxPoints) return false;
  for (std::size_t i = 0; i < p.points; ++i) {
    if (!(p.abs_e_m[i] >= Real(0) && p.abs_e_m[i] < Real(10)) || p.n[i] < 2) return false;
    if (i > 0 && !(p.abs_e_m[i] > p.abs_e_m[i - 1])) return false;
  }
  if (p.region != PulseRegion::outside_boundary_layer &&
      !(p.region == PulseRegion::outside_s_p && p.s_p_m > Real(0) && p.s_p_m < Real(10)))
    return false;
  return p.amplitude_kind == PulseAmplitude::same_as_command ||
         (p.amplitude > Real(0) && p.amplitude <= Real(1));
}

// Whether the pulses act this tick: outside the reaching law's layer (the thesis's), or
// where |s| >= s_p.
template <typename Real>
bool in_pulse_region(const PulseNumberParams<Real>& p, Real s_m, bool in_boundary_layer) {
  if (p.region == PulseRegion::outside_s_p) return std::fabs(s_m) >= p.s_p_m;
  return !in_boundary_layer;
}

// n(|e|): piecewise-linear between breakpoints, held constant beyond both ends,
// rounded to the nearest integer (halves round up).
template <typename Real>
std::uint16_t pulse_number(const PulseNumberParams<Real>& p, Real abs_e_m) {
  // An unchecked table (valid() not called) must not index out of bounds, divide by zero
  // or convert a NaN.
  const std::size_t used =
      p.points < 1 ? 1u : (p.points > kPulseTableMaxPoints ? kPulseTableMaxPoints : p.points);
  const std::size_t last = used - 1u;
  if (!(abs_e_m > p.abs_e_m[0])) return p.n[0];  // also catches NaN
  if (abs_e_m >= p.abs_e_m[last]) return p.n[last];
  std::size_t i = 1;
  while (i < last && abs_e_m > p.abs_e_m[i]) ++i;
  const Real e0 = p.abs_e_m[i - 1];
  const Real e1 = p.abs_e_m[i];
  const Real n0 = Real(p.n[i - 1]);
  const Real n1 = Real(p.n[i]);
  if (!(e1 > e0)) return p.n[i];
  const Real n = n0 + (n1 - n0) * (abs_e_m - e0) / (e1 - e0);
  return static_cast<std::uint16_t>(std::floor(n + Real(0.5)));
}

// The period actually used: never shorter than 2 samples, whatever the table holds.
template <typename Real>
std::uint16_t pulse_period(const PulseNumberParams<Real>& p, Real abs_e_m) {
  const std::uint16_t n = pulse_number(p, abs_e_m);
  return n < 2 ? std::uint16_t{2} : n;
}

template <typename Real = float>
class PulseNumberModulator {
 public:
  void reset() {
    phase_ = 0;
    period_ = 0;
    pulse_ = false;
  }

  // u_b: the reaching law's command; in_region: in_pulse_region() this tick.
  Real apply(const PulseNumberParams<Real>& p, Real u_b, Real abs_e_m, bool in_region) {
    pulse_ = false;
    if (!p.enabled || !in_region) {
      phase_ = 0;
      return u_b;
    }
    if (phase_ == 0) period_ = pulse_period(p, abs_e_m);
    pulse_ = phase_ == 0;
    phase_ = static_cast<std::uint16_t>(phase_ + 1u >= period_ ? 0u : phase_ + 1u);
    if (!pulse_) return u_b;
    const Real magnitude = p.amplitude_kind == PulseAmplitude::fixed ? p.amplitude : std::fabs(u_b);
    return -sign(u_b) * magnitude;
  }

  bool pulse_active() const { return pulse_; }  // this tick's command was reversed
  std::uint16_t period_samples() const { return period_; }
  std::uint16_t phase() const { return phase_; }  // sample index of the next tick

 private:
  std::uint16_t phase_ = 0;
  std::uint16_t period_ = 0;
  bool pulse_ = false;
};

}  // namespace servopneu::fw::control
