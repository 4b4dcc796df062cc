#pragma once
// The speed loop's ring guard: the reaching bandwidth (product_smc.hpp, k_s w_n <= B) lowered
// while the valve command rings. Why: with k_s the closed speed loop's poles sit near
// w_n sqrt(1 + k_s), and the law's acceleration feedback is its only damping where the seals
// damp little (little friction per kg: the heavy dnc32, F_c/M 1.5-6 m/s^2 on the
// commissioning campaign's twins). The valve's spool lag and the 2 ms tick take that damping
// away at the loop's frequency: seed 1's twin 45 (dnc32, 6.5 kg, 1/8-LF) rang at 20 Hz from
// the profile's start with the command swinging from -0.6 to +0.5, 2.9 mm past the target;
// seed 2's dnc32 twins near the cap ran into the end. A bandwidth of 200 or 150 rad/s
// instead of 300 settles them, but costs the high-friction axes the stiffness that breaks
// their seals free in time (docs/commissioning.md, "campaign law pass"), and which axis is
// which the model does not say (the seals' damping is not identified). The ring says it:
// `reversals` reversals of the command's sign, each beyond `command` in size, within
// `window_s`, each swing at least `growth` times as large as the one before, lower the
// bandwidth by `step` (down to `min_factor` times B); the factor comes back at
// `recovery_per_s` once the command no longer rings. A profile's own
// accelerate-decelerate-land is 2 reversals; a high-friction axis's stick-slip lurch in the
// profile swings the command as fast but dies out (seed 1's twin 7, dgpl25 on an M5 valve:
// -1, +0.16, -0.47, +0.21, -0.24), where a ring that runs away grows (twin 45: +0.19,
// -0.29, +0.36, -0.41, +0.54, -0.63); counting the dying ones cost those axes their
// stiffness and stalled them. `command` 0.15: on the campaign's seed 1 0.05 / 0.07 / 0.1
// passed more moves (86.0 / 86.5 / 85.8 % against 83.8 %; seed 2 88.8 % at 0.07 and 0.15),
// but below 0.15 the nominal unloaded vertical dnc32's stick-slip in a 10 mm profile
// (+0.07, -0.08, +0.14, -0.17, +0.18: the piston stops in each swing) counts as a ring,
// and the lowered stiffness left it 5 counts short (product_quick.toml).
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct RingGuardParams {
  bool enabled = true;
  Real command = Real(0.15);         // a reversal counts when the command is beyond this, -
  Real window_s = Real(0.2);         // the reversals count within this time
  Real reversals = Real(4);          // this many within the window: the loop rings
  Real growth = Real(0.9);           // a swing counts when this many times the last one, -
  Real step = Real(0.6);             // factor on the bandwidth per detection, (0, 1)
  Real min_factor = Real(0.4);       // bound of the factor, (0, 1]
  Real recovery_per_s = Real(0.05);  // the factor's return towards 1, 1/s
};

inline constexpr int kRingGuardMaxReversals = 8;

template <typename Real>
constexpr bool valid(const RingGuardParams<Real>& p) {
  return p.command > Real(0) && p.command <= Real(1) && p.window_s > Real(0) &&
         p.window_s < Real(10) && p.reversals >= Real(2) &&
         p.reversals <= Real(kRingGuardMaxReversals) && p.growth >= Real(0) &&
         p.growth < Real(10) && p.step > Real(0) && p.step < Real(1) && p.min_factor > Real(0) &&
         p.min_factor <= Real(1) && p.recovery_per_s >= Real(0) && p.recovery_per_s < Real(1e3);
}

template <typename Real = float>
class RingGuard {
 public:
  void reset() {
    factor_ = Real(1);
    last_sign_ = Real(0);
    peak_ = Real(0);
    last_peak_ = Real(0);
    count_ = 0;
  }

  // u: the line's command this tick; sampled: false on a tick whose command is not the
  // line's (hold, pulses, pause): time passes, nothing counts.
  void update(const RingGuardParams<Real>& p, Real u, bool sampled, Real dt_s) {
    if (!p.enabled) {
      reset();
      return;
    }
    // Ages, not times: a clock summed in float would stop after a day at 2 ms.
    for (int i = 0; i < count_; ++i)
      ages_s_[i] = ages_s_[i] < Real(10) ? ages_s_[i] + dt_s : ages_s_[i];
    if (sampled && std::fabs(u) > p.command) {
      const Real sg = sign(u);
      if (last_sign_ != Real(0) && sg != last_sign_) {
        // The swing that just ended against the one before it.
        if (peak_ >= p.growth * last_peak_)
          record(p);
        else
          count_ = 0;
        last_peak_ = peak_;
        peak_ = Real(0);
      }
      last_sign_ = sg;
      if (std::fabs(u) > peak_) peak_ = std::fabs(u);
    }
    if (!ringing(p)) factor_ += p.recovery_per_s * dt_s;
    factor_ = clamp(factor_, p.min_factor, Real(1));
  }

  // The factor on the reaching bandwidth, in [min_factor, 1]; 1 when off.
  Real factor() const { return factor_; }

 private:
  void record(const RingGuardParams<Real>& p) {
    // The newest at 0, the oldest dropped when full.
    const int n = count_ < kRingGuardMaxReversals ? count_ + 1 : kRingGuardMaxReversals;
    for (int i = n - 1; i > 0; --i) ages_s_[i] = ages_s_[i - 1];
    ages_s_[0] = Real(0);
    count_ = n;
    if (reversals_within(p.window_s) >= static_cast<int>(p.reversals)) {
      factor_ *= p.step;
      count_ = 0;  // the next detection needs a ring of its own at the lower bandwidth
    }
  }

  int reversals_within(Real window_s) const {
    int n = 0;
    for (int i = 0; i < count_; ++i)
      if (ages_s_[i] <= window_s) ++n;
    return n;
  }

  bool ringing(const RingGuardParams<Real>& p) const {
    return count_ > 0 && reversals_within(p.window_s) > 0;
  }

  Real ages_s_[kRingGuardMaxReversals] = {};  // of the reversals counted, newest first
  Real factor_ = Real(1);
  Real last_sign_ = Real(0);
  Real peak_ = Real(0);       // the largest |command| of the swing under way
  Real last_peak_ = Real(0);  // that of the swing before it
  int count_ = 0;
};

}  // namespace servopneu::fw::control
