#pragma once
// The unit's use of the demand generator (firmware/motion/): per-move limits from the PLC
// profile objects, and the braking ramp of halt, quick stop and the watchdog reaction.
// The generator plans with one acceleration bound, so a move uses the smaller of the
// profile acceleration and deceleration (never exceeds either). A brake is a trapezoid to
// the stopping point at the given deceleration, whatever demand kind is selected: the
// shortest stop is what a quick stop asks for.
#include <algorithm>
#include <cmath>

#include "firmware/motion/demand_generator.hpp"

namespace servopneu::fw::unit {

template <typename Real = float>
struct MoveProfile {
  Real v_max_m_s = 0;
  Real a_max_m_s2 = 0;
  Real d_max_m_s2 = 0;
};

template <typename Real = float>
class DemandChannel {
 public:
  void configure(const motion::DemandConfig<Real>& cfg) {
    cfg_ = cfg;
    generator_.configure(cfg);
  }

  void hold(Real y_m) {
    generator_.hold(y_m);
    braking_ = false;
  }

  void move_to(Real target_m, const MoveProfile<Real>& profile) {
    motion::DemandConfig<Real> cfg = cfg_;
    cfg.limits.v_max_m_s = profile.v_max_m_s;
    cfg.limits.a_max_m_s2 = std::min(profile.a_max_m_s2, profile.d_max_m_s2);
    generator_.configure(cfg);
    generator_.move_to(target_m);
    generator_.configure(cfg_);
    braking_ = false;
  }

  void brake(Real deceleration_m_s2) {
    const motion::Demand<Real> now = generator_.current();
    const Real decel = std::max(deceleration_m_s2, Real(1e-6));
    const Real stop_m = now.y_m + now.v_m_s * std::fabs(now.v_m_s) / (Real(2) * decel);
    motion::DemandConfig<Real> cfg = cfg_;
    cfg.kind = motion::DemandKind::trapezoid;
    cfg.limits.a_max_m_s2 = decel;
    cfg.limits.v_max_m_s = std::max(std::fabs(now.v_m_s), Real(1e-6));
    generator_.configure(cfg);
    generator_.move_to(stop_m);
    generator_.configure(cfg_);
    braking_ = true;
  }

  void update(Real dt_s) { generator_.update(dt_s); }
  motion::Demand<Real> demand() const { return generator_.current(); }
  bool stopped() const { return generator_.done(); }
  bool arrived() const { return generator_.done() && !braking_; }

 private:
  motion::DemandConfig<Real> cfg_{};
  motion::DemandGenerator<Real> generator_{};
  bool braking_ = false;
};

}  // namespace servopneu::fw::unit
