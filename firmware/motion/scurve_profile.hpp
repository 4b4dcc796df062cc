#pragma once
// Jerk-limited point-to-point move (double S: bounded v, a and j), planned from any
// current state (y0, v0, a0) so that "change set immediately" replans a moving demand
// without a jump in y, v or a:
//   1. bring a to zero at j_max (the state then has a = 0, v1 = v0 + a0|a0|/(2 j_max));
//   2. if the target cannot be reached without overshoot from there, stop at rest first;
//   3. change velocity to a peak, cruise, change velocity to zero, each velocity change a
//      jerk-limited S (Biagiotti & Melchiorri, "Trajectory Planning for Automatic
//      Machines and Robots", Springer 2008, sec. 3.4, with zero boundary accelerations).
// The peak velocity is found by bisection when v_max is not reached. Step 1 and the stop
// of step 2 make the replanned move continuous but not time-optimal (an exact optimum from
// a0 != 0 needs the full 7-phase case analysis; a restart is a rare event).
#include <algorithm>
#include <cmath>

#include "firmware/motion/demand.hpp"
#include "firmware/motion/piecewise_profile.hpp"

namespace servopneu::fw::motion {

template <typename Real = float>
class SCurveProfile {
 public:
  void plan(const Demand<Real>& from, Real target_m, const MotionLimits<Real>& limits) {
    v_max_ = std::max(limits.v_max_m_s, kTiny);
    a_max_ = std::max(limits.a_max_m_s2, kTiny);
    j_max_ = std::max(limits.j_max_m_s3, kTiny);
    profile_.start(from);
    if (from.a_m_s2 != Real(0))
      profile_.append_jerk(std::fabs(from.a_m_s2) / j_max_, from.a_m_s2 > 0 ? -j_max_ : j_max_);
    for (int part = 0; part < 2; ++part) {
      const Demand<Real> s = profile_.end_state();
      const Real dist = target_m - s.y_m;
      const Real dir =
          dist > Real(0) ? Real(1) : (dist < Real(0) ? Real(-1) : sign_or_one(s.v_m_s));
      const Real h = dir * dist;  // >= 0
      const Real v = part == 0 ? dir * s.v_m_s : std::max(Real(0), dir * s.v_m_s);
      // After a stop the residual v is rounding only: the second pass never stops again.
      if (part == 0 && (v < Real(0) || change_distance(v, Real(0)) > h)) {
        append_velocity_change(s.v_m_s, Real(0));
        continue;
      }
      const Real v_peak = peak_velocity(v, h);
      const Real d = change_distance(v, v_peak) + change_distance(v_peak, Real(0));
      append_velocity_change(dir * v, dir * v_peak);
      if (v_peak > Real(0)) profile_.append_jerk(std::max(Real(0), h - d) / v_peak, Real(0));
      append_velocity_change(dir * v_peak, Real(0));
      break;
    }
    profile_.finish(target_m);
  }

  Demand<Real> at(Real t_s) const { return profile_.at(t_s); }
  Real duration_s() const { return profile_.duration_s(); }
  Real target_m() const { return profile_.target_m(); }

 private:
  static constexpr Real kTiny = Real(1e-9);
  static constexpr int kBisections = 48;  // halves the bracket to below float resolution
  static Real sign_or_one(Real x) { return x < Real(0) ? Real(-1) : Real(1); }

  // Durations of a jerk-limited velocity change by dv >= 0 from a = 0 to a = 0: jerk
  // phases of t_j each around a constant-acceleration phase of t_a.
  void change_times(Real dv, Real& t_j, Real& t_a) const {
    if (dv * j_max_ >= a_max_ * a_max_) {
      t_j = a_max_ / j_max_;
      t_a = dv / a_max_ - t_j;
    } else {
      t_j = std::sqrt(dv / j_max_);
      t_a = 0;
    }
  }

  // A symmetric change covers the mean of the two velocities times its duration.
  Real change_distance(Real v_from, Real v_to) const {
    Real t_j, t_a;
    change_times(std::fabs(v_to - v_from), t_j, t_a);
    return Real(0.5) * (v_from + v_to) * (Real(2) * t_j + t_a);
  }

  void append_velocity_change(Real v_from, Real v_to) {
    Real t_j, t_a;
    change_times(std::fabs(v_to - v_from), t_j, t_a);
    const Real j = v_to >= v_from ? j_max_ : -j_max_;
    profile_.append_jerk(t_j, j);
    profile_.append_jerk(t_a, Real(0));
    profile_.append_jerk(t_j, -j);
  }

  // Highest peak in [v, max(v_max, v)] whose accelerate-and-stop distance fits in h.
  Real peak_velocity(Real v, Real h) const {
    const Real total_at_vmax = change_distance(v, v_max_) + change_distance(v_max_, Real(0));
    if (total_at_vmax <= h) return v_max_;  // also lowers a v above a reduced v_max
    if (v >= v_max_) return v;              // reduced limit and no room: keep v, then stop
    Real lo = v, hi = v_max_;
    for (int i = 0; i < kBisections; ++i) {
      const Real mid = Real(0.5) * (lo + hi);
      (change_distance(v, mid) + change_distance(mid, Real(0)) <= h ? lo : hi) = mid;
    }
    return lo;
  }

  Real v_max_ = 1, a_max_ = 1, j_max_ = 1;
  PiecewiseProfile<Real, 11> profile_{};
};

}  // namespace servopneu::fw::motion
