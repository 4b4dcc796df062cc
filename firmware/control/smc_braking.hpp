#pragma once
// Braking from the stopping distance (product law, product_smc.hpp): the speed the sliding
// line may ask for at an error e is bounded by the speed from which the axis can still
// stop within |e|, so that a piston that lags the profile (or a raw step) decelerates
// along a curve it can follow instead of a line that asks for more deceleration than the
// valve and the chambers give, and arrives without overshoot.
//
// The deceleration the axis can give, per direction, from the nominal model: braking a move
// towards +x the rod-side chamber B fills towards supply while A exhausts, so the braking
// force is at most (p_s - p_atm) A_b; towards -x it is (p_s - p_atm) A_a. Of that only
// decel_fraction is taken (the load, the spring and gravity are not in the model, and the
// pressure needs time to change: that time is reaction_s, w_n-scaled below). With a
// reaction time t_r before the deceleration a acts, the piston stops within
//   |e| = v t_r + v^2 / (2 a)   <=>   v_stop = a (sqrt(t_r^2 + 2 |e| / a) - t_r).
#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct BrakingParams {
  bool enabled = true;
  Real decel_fraction = Real(0.1);  // of the full-supply braking force
  Real reaction_periods = Real(1);  // t_r = reaction_periods / w_n(y)
};

template <typename Real>
constexpr bool valid(const BrakingParams<Real>& p) {
  return p.decel_fraction > Real(0) && p.decel_fraction <= Real(1) &&
         p.reaction_periods >= Real(0) && p.reaction_periods < Real(100);
}

// The largest speed towards the target at error e_m (target - position) from which the
// axis stops on the target; +infinity when braking is off. NaN-safe: a NaN error gives NaN
// (the caller's clamp then keeps its other bounds out of the comparison).
template <typename Real>
Real stopping_speed_m_s(const BrakingParams<Real>& p, const PneumaticAxisModel<Real>& m, Real e_m,
                        Real natural_frequency_rad_s) {
  if (!p.enabled) return Real(INFINITY);
  const PistonAreas<Real> areas = piston_areas(m);
  // A move towards +x (e > 0) is braked by chamber B.
  const Real area = e_m > Real(0) ? areas.b_m2 : areas.a_m2;
  const Real a = p.decel_fraction * (m.supply_pa - m.atmospheric_pa) * area / m.moving_mass_kg;
  const Real t_r =
      natural_frequency_rad_s > Real(0) ? p.reaction_periods / natural_frequency_rad_s : Real(0);
  const Real d = std::fabs(e_m);
  return a * (std::sqrt(t_r * t_r + Real(2) * d / a) - t_r);
}

}  // namespace servopneu::fw::control
