#pragma once
// Aim past the target (product law, product_smc.hpp): the sliding line of the primary move
// is aimed aim_counts beyond the target in the move's direction, until the piston has
// reached the target or has come to rest after the profile.
//
// Why: the line slows the piston as the error shrinks, so the move ends in the Stribeck
// region and the seal sticks short of the target with its friction at Coulomb level in the
// direction of the move. Going on from there needs a breakaway: the force rises to static
// friction and the excess over Coulomb friction throws the piston a lurch past the target
// (tens of counts, docs/product-law-log.md). Stuck on or just past the target instead, the last
// counts are taken back against the friction: the seal's force then has the whole range
// from +F_c to -F_s to give in pre-sliding before it breaks away the other way.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct AimParams {
  Real aim_counts = Real(0);  // 0: off (the line aims at the target)
  Real rest_s = Real(0.05);   // at rest this long after the profile: the aim ends
};

template <typename Real>
constexpr bool valid(const AimParams<Real>& p) {
  return p.aim_counts >= Real(0) && p.aim_counts < Real(1e4) && p.rest_s >= Real(0) &&
         p.rest_s < Real(10);
}

template <typename Real = float>
class AimPast {
 public:
  void reset() {
    direction_ = 0;
    rest_s_ = 0;
  }

  // y_d_dot: the demand's speed; e_m: target - position; v_m_s: speed estimate.
  void update(const AimParams<Real>& p, Real y_d_dot_m_s, bool demand_at_rest, Real e_m, Real v_m_s,
              Real rest_speed_m_s, Real dt_s) {
    if (p.aim_counts <= Real(0)) {
      reset();
      return;
    }
    if (!demand_at_rest) {
      if (y_d_dot_m_s != Real(0)) direction_ = sign(y_d_dot_m_s);
      rest_s_ = 0;
      return;
    }
    if (direction_ == Real(0)) return;
    rest_s_ = std::fabs(v_m_s) <= rest_speed_m_s ? rest_s_ + dt_s : Real(0);
    if (e_m * direction_ <= Real(0) || rest_s_ >= p.rest_s) reset();
  }

  // Added to the error the line sees (m).
  Real offset_m(const AimParams<Real>& p, Real count_m) const {
    return direction_ * p.aim_counts * count_m;
  }
  bool aiming() const { return direction_ != Real(0); }

 private:
  Real direction_ = 0;  // of the move being aimed, 0: not aiming
  Real rest_s_ = 0;
};

}  // namespace servopneu::fw::control
