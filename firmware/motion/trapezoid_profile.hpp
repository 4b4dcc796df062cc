#pragma once
// Point-to-point move with a trapezoidal velocity (bounded v and a, unbounded jerk),
// planned from any current state (y0, v0): CiA 402 "change set immediately" replans from
// where the demand is, moving. If the target cannot be reached without overshoot (moving
// away, or too fast to stop in the distance left) the profile first stops at a_max and
// then moves back from rest. Time-optimal for each of those two parts.
#include <algorithm>
#include <cmath>

#include "firmware/motion/demand.hpp"
#include "firmware/motion/piecewise_profile.hpp"

namespace servopneu::fw::motion {

template <typename Real = float>
class TrapezoidProfile {
 public:
  void plan(const Demand<Real>& from, Real target_m, const MotionLimits<Real>& limits) {
    const Real v_max = std::max(limits.v_max_m_s, kTiny);
    const Real a_max = std::max(limits.a_max_m_s2, kTiny);
    profile_.start(from);
    for (int part = 0; part < 2; ++part) {
      const Demand<Real> s = profile_.end_state();
      const Real dist = target_m - s.y_m;
      const Real dir =
          dist > Real(0) ? Real(1) : (dist < Real(0) ? Real(-1) : sign_or_one(s.v_m_s));
      const Real h = dir * dist;  // >= 0
      const Real v = part == 0 ? dir * s.v_m_s : std::max(Real(0), dir * s.v_m_s);
      // After a stop the residual v is rounding only: the second pass never stops again.
      if (part == 0 && (v < Real(0) || v * v > Real(2) * a_max * h)) {
        // Stop first; the second pass moves back from rest.
        profile_.append_acceleration(std::fabs(v) / a_max, -dir * sign_or_one(v) * a_max);
        continue;
      }
      const Real v_peak = std::min(v_max, std::sqrt(a_max * h + Real(0.5) * v * v));
      const Real d_change = std::fabs(v_peak * v_peak - v * v) / (Real(2) * a_max);
      const Real d_stop = v_peak * v_peak / (Real(2) * a_max);
      profile_.append_acceleration(std::fabs(v_peak - v) / a_max,
                                   dir * (v_peak >= v ? a_max : -a_max));
      if (v_peak > Real(0))
        profile_.append_acceleration(std::max(Real(0), h - d_change - d_stop) / v_peak, Real(0));
      profile_.append_acceleration(v_peak / a_max, -dir * a_max);
      break;
    }
    profile_.finish(target_m);
  }

  Demand<Real> at(Real t_s) const { return profile_.at(t_s); }
  Real duration_s() const { return profile_.duration_s(); }
  Real target_m() const { return profile_.target_m(); }

 private:
  static constexpr Real kTiny = Real(1e-9);
  static Real sign_or_one(Real x) { return x < Real(0) ? Real(-1) : Real(1); }

  PiecewiseProfile<Real, 5> profile_{};
};

}  // namespace servopneu::fw::motion
