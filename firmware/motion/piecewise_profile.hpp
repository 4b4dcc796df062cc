#pragma once
// A demand made of segments of constant jerk (or constant acceleration with a jump at the
// segment start, for the trapezoid), each stored with its own initial state so that any t
// is evaluated in closed form: no integration drift, however long the move. After the last
// segment the demand is exactly the target at rest.
#include <array>
#include <cstddef>

#include "firmware/motion/demand.hpp"

namespace servopneu::fw::motion {

template <typename Real, std::size_t MaxSegments>
class PiecewiseProfile {
 public:
  // Starts a new profile at `from`; segments then continue from the end of the last one.
  void start(const Demand<Real>& from) {
    count_ = 0;
    start_ = from;
    end_ = from;
    total_s_ = 0;
    target_m_ = from.y_m;
  }

  // A segment of constant jerk; acceleration continues from the previous segment.
  void append_jerk(Real duration_s, Real jerk_m_s3) { append(duration_s, end_.a_m_s2, jerk_m_s3); }

  // A segment of constant acceleration, jumping to it at its start (trapezoid profiles).
  void append_acceleration(Real duration_s, Real a_m_s2) { append(duration_s, a_m_s2, Real(0)); }

  // Declares where the profile ends: after the last segment the demand is (target, 0, 0)
  // exactly, whatever rounding the segments accumulated.
  void finish(Real target_m) { target_m_ = target_m; }

  Demand<Real> at(Real t_s) const {
    if (t_s <= Real(0) || count_ == 0) return count_ == 0 ? rest() : start_;
    if (t_s >= total_s_) return rest();
    std::size_t i = 0;
    while (i + 1 < count_ && t_s >= seg_[i + 1].t0_s) ++i;
    const Segment& s = seg_[i];
    return evaluate(s, t_s - s.t0_s);
  }

  // The state reached at the end of the segments (before the snap to the target).
  const Demand<Real>& end_state() const { return end_; }
  Real duration_s() const { return total_s_; }
  Real target_m() const { return target_m_; }
  std::size_t segments() const { return count_; }

 private:
  struct Segment {
    Real t0_s, duration_s;
    Real y0_m, v0_m_s, a0_m_s2, j_m_s3;
  };

  static Demand<Real> evaluate(const Segment& s, Real tau) {
    const Real half = Real(0.5), sixth = Real(1) / Real(6);
    return {s.y0_m + tau * (s.v0_m_s + tau * (half * s.a0_m_s2 + tau * sixth * s.j_m_s3)),
            s.v0_m_s + tau * (s.a0_m_s2 + half * tau * s.j_m_s3), s.a0_m_s2 + tau * s.j_m_s3};
  }

  void append(Real duration_s, Real a0, Real jerk) {
    if (!(duration_s > Real(0)) || count_ >= MaxSegments) return;
    const Segment s{total_s_, duration_s, end_.y_m, end_.v_m_s, a0, jerk};
    seg_[count_++] = s;
    end_ = evaluate(s, duration_s);
    total_s_ += duration_s;
  }

  Demand<Real> rest() const { return {target_m_, Real(0), Real(0)}; }

  std::array<Segment, MaxSegments> seg_{};
  std::size_t count_ = 0;
  Demand<Real> start_{};
  Demand<Real> end_{};
  Real total_s_ = 0;
  Real target_m_ = 0;
};

}  // namespace servopneu::fw::motion
