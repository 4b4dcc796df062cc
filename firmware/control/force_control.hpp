#pragma once
// The force loop of force mode (docs/plc.md "Force mode"): the piston force from the
// chamber pressures, and a pressure-difference loop that makes it follow a set value.
//
//   F      = (p_A - p_atm) A_A - (p_B - p_atm) A_B   (the atmosphere acts on the rod end)
//   u_eff  = (dF_ref/dt + K v + w (F_ref - F) + (w / T_i) int (F_ref - F) dt) / K_q(y)
//   u      = dead_zone_compensate(u_eff, valve overlap)
//
// from the axis model at the measured pressures and the piston's position:
// dF/dt = K_q u_eff - K v. K_q is the valve's pressure gain (the force rate per unit
// command beyond the overlap, N/s: the ISO 6358 flows of the open spool into one chamber
// and out of the other at the pressures there, so it falls as the filling chamber nears
// supply), K the air's stiffness (N/m): a piston that moves on (compressing a spring, or
// into nothing) takes force away at K v. So the feed-forward (dF_ref/dt + K v) / K_q makes
// the force follow its ramp without waiting for an error, and the loop F_ref - F decays at
// w rad/s whatever the cylinder, supply and position. The integral takes up what the
// model leaves (the spool's leakage near the centre, the conductance's error). Fixed-size
// state, no heap.
#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

// The largest force the supply can hold in direction `pushing` (+, towards larger
// positions) or not: one chamber at the supply, the other at the atmosphere. A set value
// beyond it can never be reached (the loop would saturate with bit 10 never rising).
template <typename Real>
Real reachable_force_n(const PneumaticAxisModel<Real>& m, bool pushing) {
  const PistonAreas<Real> areas = piston_areas(m);
  return (m.supply_pa - m.atmospheric_pa) * (pushing ? areas.a_m2 : areas.b_m2);
}

template <typename Real = float>
struct ForceLoopGains {
  Real bandwidth_rad_s = Real(40);
  Real integral_time_s = Real(0.06);  // 0 = no integral
  Real filter_s = Real(0.004);        // 0 = no filter
};

template <typename Real = float>
struct ForceLoopInput {
  Real dt_s = 0;
  Real reference_n = 0;         // F_ref, the ramped set value
  Real reference_rate_n_s = 0;  // its rate this tick
  Real force_n = 0;             // measured, unfiltered
  ForcePlant<Real> plant{};     // K_q and K at the piston's position and pressures
  Real velocity_m_s = 0;        // the piston's (estimated) velocity
  Real valve_overlap = 0;       // fraction of the spool travel
  Real u_limit = 1;
};

template <typename Real = float>
class ForceLoop {
 public:
  // Bumpless start on the force as measured now.
  void reset(Real force_n) {
    filtered_n_ = force_n;
    integral_n_s_ = 0;
  }

  Real update(const ForceLoopGains<Real>& g, const ForceLoopInput<Real>& in) {
    filtered_n_ = lowpass_step(filtered_n_, in.force_n, in.dt_s, g.filter_s);
    const Real error_n = in.reference_n - filtered_n_;
    const Real ki = g.integral_time_s > Real(0) ? g.bandwidth_rad_s / g.integral_time_s : Real(0);
    const Real rate_n_s = in.reference_rate_n_s + in.plant.stiffness_n_per_m * in.velocity_m_s +
                          g.bandwidth_rad_s * error_n + ki * integral_n_s_;
    // The gain of the direction the command goes; near supply one path gives little, and a
    // floor keeps the division sane there (the other chamber's path still works).
    const Real up = in.plant.rate_up_n_s;
    const Real down = in.plant.rate_down_n_s;
    const Real floor = Real(0.05) * (up + down) + Real(1);
    const Real gain =
        rate_n_s >= Real(0) ? (up > floor ? up : floor) : (down > floor ? down : floor);
    const Real u_eff = rate_n_s / gain;
    const Real u = dead_zone_compensate(u_eff, in.valve_overlap, kOverlapBand);
    const Real limited = clamp(u, -in.u_limit, in.u_limit);
    // Anti-windup: no integration into a saturated command.
    const bool pushing_further =
        (u > in.u_limit && error_n > 0) || (u < -in.u_limit && error_n < 0);
    if (ki > Real(0) && !pushing_further) integral_n_s_ += error_n * in.dt_s;
    return limited;
  }

  Real filtered_force_n() const { return filtered_n_; }

 private:
  // |u_eff| over which the overlap compensation blends in (as the product law's default).
  static constexpr Real kOverlapBand = Real(0.002);
  Real filtered_n_ = 0;
  Real integral_n_s_ = 0;
};

}  // namespace servopneu::fw::control
