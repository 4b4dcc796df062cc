#pragma once
// Gains of the product sliding mode law (product_smc.hpp) from the nominal axis model at
// the piston's position (pneumatic_axis_model.hpp): the surface slope follows the
// air-spring frequency, the command per m/s follows the valve's speed gain, the damping
// gain follows both. Scheduling off takes the model at mid-stroke for every position
// (the fixed-gain design the ablation compares against).
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct ScheduleParams {
  bool enabled = true;
  Real bandwidth_ratio = Real(0.1);  // lambda / w_n: slope of the sliding line
  Real lambda_min_per_s = Real(5);
  Real lambda_max_per_s = Real(60);
  Real damping_ratio = Real(0.7);  // of the air spring, set by the acceleration feedback
  // Air-spring frequency above which the speed loop's gains fall (rolloff_factor; 0: off).
  Real rolloff_rad_s = Real(150);
};

template <typename Real>
constexpr bool valid(const ScheduleParams<Real>& p) {
  return p.bandwidth_ratio > Real(0) && p.bandwidth_ratio < Real(10) &&
         p.lambda_min_per_s > Real(0) && p.lambda_min_per_s <= p.lambda_max_per_s &&
         p.lambda_max_per_s < Real(1e4) && p.damping_ratio >= Real(0) &&
         p.damping_ratio < Real(10) && p.rolloff_rad_s >= Real(0) && p.rolloff_rad_s < Real(1e4);
}

// The factor on the speed loop's gains (the line's k_s, the air-spring damping, the
// end-game's breakaway brake) at the air-spring frequency w_n: (rolloff / w_n)^2 above
// rolloff, 1 below it and when rolloff is 0. Why: the unit's speed feedback acts through the
// 2 ms tick, the state filter and the valve's spool (about 100 Hz on an MPYE), which together
// lag the closed speed loop, whose poles sit near w_n sqrt(1 + k_s), by about 90 degrees at
// 40-60 Hz. There the acceleration feedback no longer damps the air spring but drives it.
// An unloaded dnc32 or dsnu25 near its cap end at 7 bar (w_n 250-280 rad/s) rang at 45 Hz
// with the full gains, up to 13 mm peak to peak, until the sensor's plausibility tripped
// the safe state (docs/product-law-log.md, "The speed loop's roll-off"). A square law: at
// w_n = 250 it leaves 0.36 of the gains, the stable region measured on the twin there. The
// position gain k_s lambda is kept (lambda raised as k_s falls), so the piston still reaches
// its target against friction.
template <typename Real>
Real rolloff_factor(const ScheduleParams<Real>& p, Real natural_frequency_rad_s) {
  if (!(p.rolloff_rad_s > Real(0)) || !(natural_frequency_rad_s > p.rolloff_rad_s)) return Real(1);
  const Real r = p.rolloff_rad_s / natural_frequency_rad_s;
  return r * r;
}

template <typename Real = float>
struct ScheduledGains {
  Real lambda_per_s = 0;  // s = e' + lambda*e
  Real u_per_m_s = 0;     // 1/K_v: command per m/s of speed
  Real u_per_m_s2 = 0;    // acceleration (damping) feedback, 2 zeta / (w_n K_v)
  Real u_per_m_s3 = 0;    // jerk feed-forward, M/K_q = 1/(w_n^2 K_v)
  Real u_per_n_s = 0;     // force-rate feed-forward, 1/K_q
  Real natural_frequency_rad_s = 0;
};

template <typename Real>
ScheduledGains<Real> scheduled_gains(const ScheduleParams<Real>& p,
                                     const PneumaticAxisModel<Real>& model, Real y_m) {
  const Real at_m = p.enabled ? y_m : model.stroke_m / Real(2);
  const AxisOperatingPoint<Real> op = operating_point(model, at_m);
  ScheduledGains<Real> g;
  const Real wn = op.natural_frequency_rad_s;
  Real lambda = p.bandwidth_ratio * wn;
  lambda = lambda < p.lambda_min_per_s ? p.lambda_min_per_s : lambda;
  lambda = lambda > p.lambda_max_per_s ? p.lambda_max_per_s : lambda;
  g.lambda_per_s = lambda;
  g.natural_frequency_rad_s = wn;
  g.u_per_m_s = Real(1) / op.velocity_gain_m_s;
  g.u_per_m_s2 = Real(2) * p.damping_ratio / (wn * op.velocity_gain_m_s);
  g.u_per_m_s3 = Real(1) / (wn * wn * op.velocity_gain_m_s);
  g.u_per_n_s = Real(1) / op.force_rate_n_per_s;
  return g;
}

// The speed loop's gain k_s (product_smc.hpp) bounded by the air-spring frequency w_n at the
// piston: k_s w_n <= reaching_bandwidth (0: no bound), that bound lowered in proportion for
// a valve larger than the reference one: reaching_bandwidth * min(1, reference / C), C the
// model's valve conductance (reference_conductance 0: not lowered). Why: on the
// commissioning campaign's twins the speed loop of the axes with the 1/4 valve (twice the
// conductance of the 1/8-HF the bound was set on) rang at 25-35 Hz and ran into an end
// (light dnc32 and dsnu25 near the cap, and a 3.5 kg dnc32 with w_n 36-54 rad/s: not a
// matter of w_n), where half the bound held them (docs/commissioning.md, "campaign law
// pass"). The smaller valves keep the bound as it was.
template <typename Real>
Real bounded_reaching_gain(Real k_s, Real natural_frequency_rad_s, Real reaching_bandwidth_rad_s,
                           Real reference_conductance, Real conductance) {
  const Real wn = natural_frequency_rad_s;
  if (!(wn > Real(0)) || !(reaching_bandwidth_rad_s > Real(0))) return k_s;
  Real bandwidth = reaching_bandwidth_rad_s;
  if (reference_conductance > Real(0) && conductance > reference_conductance)
    bandwidth *= reference_conductance / conductance;
  return k_s * wn > bandwidth ? bandwidth / wn : k_s;
}

}  // namespace servopneu::fw::control
