#pragma once
// The valve's flow gain as the profile shows it, for the product law (product_smc.hpp): how
// far the piston travelled against how far the nominal model's speed gain K_v says the
// commands sent should have taken it. A ratio R above min_ratio means the valve gives more
// flow than the unit was told of (the MPYE-5-1/4 on a unit set up for the 1/8-HF: R about
// 2); the law then schedules its gains from the model with R times its valve conductance,
// as if it had been told that valve: the command per m/s and the reaching bandwidth's bound
// (smc_schedule.hpp, bounded_reaching_gain()) both follow it.
//
// Why: with half the seal friction and that valve the speed loop's real gain is twice what
// the schedule assumes; after the profile a stick-slip lurch starts a 75 Hz ring that
// doubles each half period and runs the piston into an end (docs/product-law-log.md, "The perturbed
// twins' runaways"). The learned speed gain (smc_speed_gain_learner.hpp) needs quasi-steady
// sliding samples and gets none in a short move; the ring guard (smc_ring_guard.hpp) needs
// swings and is too late. Travel against predicted travel needs neither: it integrates
// over the whole profile, lurches included, and is ready when the profile ends.
//
// The sums over the profile (the demand moving), both signed in the move's direction:
// predicted += K_v u_eff dt (u_eff the command sent lag_ticks before, beyond the overlap;
// the piston integrates it, dF/dt = K_q u - K v), travelled += v dt. A sum of |u_eff| or
// of v sign(u_eff) tells nothing here: in a stick-slip move the law brakes each lurch, and
// the commands that cancel are what the larger valve needs less of (on the 1 mm move of
// docs/product-law-log.md the net command is 1/11 of the nominal valve's for more travel). R =
// travelled / predicted once the piston travelled min_travel (10 where the net command
// predicts less than a tenth of it, or none); a ratio below min_ratio is 1 (the valve as
// told: a stick-slip lurch on the nominal twin alone shows more travel than predicted, and a
// slower axis is the learned gain's and the end-game's), above it R is bounded to max_ratio. Each
// new profile sums anew; until it has travelled the last profile's R holds. reset(): R = 1.
// The slower side (slow_ratio, off by default): a ratio below slow_ratio, once the profile
// has travelled slow_min_travel, scales the valve down as well (bounded by slow_bound), and
// slow_bounded lowers the reaching bandwidth's bound with it.
#include <cmath>

#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct ObservedValveParams {
  // Off by default: on the perturbed grid 346 -> 352 moves pass (17 -> 8 end more than 1 mm
  // off), product.toml 1916 -> 1920, product_long.toml 522 -> 523, but product_quick.toml
  // loses one (47 -> 46: a 1 mm move of the 10 kg dnc32 overshoots 0.503 mm instead of 0.482;
  // docs/product-law-log.md, "The observed valve").
  bool enabled = false;
  Real min_travel_m = Real(0.0005);  // travel in the profile before R counts, m
  Real min_ratio = Real(8);          // ratio below this: the valve the unit was told of
  Real max_ratio = Real(2.5);        // bound of R (the 1/4 valve on a 1/8-HF unit: 2), -
  Real min_command = Real(0.005);    // |u_eff| beyond the overlap a tick needs, -
  // The observed valve only once the profile has ended (the runaways start after it); off:
  // also in the profile, as soon as the piston travelled min_travel (better: the perturbed
  // grid's runaways 8 of 17 left against 14 with it on).
  bool after_profile = false;
  // The slower valve (0: off, the default): a ratio below slow_ratio is taken too, bounded
  // below by slow_bound, so that the command per m/s (and the creep's force rate) follow a
  // valve that gives less flow than told (the MPYE-5-1/8-LF on a 1/8-HF unit; a payload the
  // unit was not told of lags the profile and reads the same). Off: with 0.7 (10 mm) the
  // perturbed grid passes 368 -> 385, but product.toml 1963 -> 1954 and product_long.toml
  // 530 -> 515 (the told valve reads slower on the light axes' fast moves and the loop, 1/R
  // stiffer, rings; docs/product-law-log.md, "The observed valve, the slower side").
  Real slow_ratio = Real(0);
  Real slow_bound = Real(0.5);
  // Travel in the profile before a slower valve counts, m: the net command also builds the
  // force that accelerates the mass and turns the seal friction, which reads as a slower
  // valve over a short travel (predicted = travelled + dF/K). 5 / 10 / 20 mm: 378 / 385 /
  // 375 perturbed moves pass.
  Real slow_min_travel_m = Real(0.01);
  // Where the valve reads slower, the reaching bandwidth's bound (k_s w_n, smc_schedule.hpp)
  // is lowered by the ratio too, so that the speed loop's real bandwidth stays within the
  // bound should the valve be the told one after all (a light axis reads slower on a fast
  // move, and its loop, stiffened by 1/R, rings and runs into an end).
  bool slow_bounded = false;
};

template <typename Real>
constexpr bool valid(const ObservedValveParams<Real>& p) {
  return p.min_travel_m > Real(0) && p.min_travel_m < Real(1) && p.min_ratio >= Real(1) &&
         p.min_ratio <= Real(10) && p.max_ratio >= Real(1) && p.max_ratio <= Real(10) &&
         p.min_command >= Real(0) && p.min_command < Real(1) && p.slow_ratio >= Real(0) &&
         p.slow_ratio <= Real(1) && p.slow_bound > Real(0) && p.slow_bound <= Real(1) &&
         p.slow_min_travel_m > Real(0) && p.slow_min_travel_m < Real(1);
}

template <typename Real = float, int LagTicks = 2>
class ObservedValve {
  static_assert(LagTicks >= 1 && LagTicks <= 8, "a lag of 1-8 ticks");
  static constexpr Real kMaxRaw = Real(10);  // the raw ratio's bound (min_ratio's range)

 public:
  void reset() {
    ratio_ = Real(1);
    predicted_m_ = Real(0);
    travelled_m_ = Real(0);
    in_profile_ = false;
    for (Real& u : sent_) u = Real(0);
    head_ = 0;
  }

  // One tick: profile the demand moving, v_m_s the filtered speed, kv_nominal_m_s the
  // nominal model's K_v at the piston, overlap the model's, u_sent the command sent this tick.
  void update(const ObservedValveParams<Real>& p, bool profile, Real v_m_s, Real kv_nominal_m_s,
              Real overlap, Real u_sent, Real dt_s) {
    const Real u_then = sent_[head_];
    sent_[head_] = u_sent;
    head_ = (head_ + 1) % LagTicks;
    if (profile && !in_profile_) {
      predicted_m_ = Real(0);
      travelled_m_ = Real(0);
    }
    in_profile_ = profile;
    if (!p.enabled || !profile || !(kv_nominal_m_s > Real(0)) || !std::isfinite(v_m_s)) return;
    const Real u_eff = u_then > Real(0) ? u_then - overlap : u_then + overlap;
    const bool beyond =
        u_then != Real(0) && u_eff * u_then > Real(0) && std::fabs(u_eff) >= p.min_command;
    if (beyond) predicted_m_ += kv_nominal_m_s * u_eff * dt_s;
    travelled_m_ += v_m_s * dt_s;
    const Real travel = std::fabs(travelled_m_);
    if (travel >= p.min_travel_m) {
      // In the direction travelled; a net command the other way or none predicts nothing.
      const Real toward = travelled_m_ > Real(0) ? predicted_m_ : -predicted_m_;
      const Real r = toward * kMaxRaw > travel ? travel / toward : kMaxRaw;
      if (r >= p.min_ratio)
        ratio_ = r < p.max_ratio ? r : p.max_ratio;
      else if (r < p.slow_ratio && travel >= p.slow_min_travel_m)
        ratio_ = r > p.slow_bound ? r : p.slow_bound;
      else
        ratio_ = Real(1);
    }
  }

  // The factor on the model's valve conductance (1: the model as told).
  Real ratio(const ObservedValveParams<Real>& p) const {
    return p.enabled && !(p.after_profile && in_profile_) ? ratio_ : Real(1);
  }

  // The factor on the reaching bandwidth's bound: the ratio where slow_bounded and below 1.
  Real bandwidth_factor(const ObservedValveParams<Real>& p) const {
    const Real r = ratio(p);
    return p.slow_bounded && r < Real(1) ? r : Real(1);
  }

  // The model the gains are scheduled from: the told one with the observed valve.
  PneumaticAxisModel<Real> model(const ObservedValveParams<Real>& p,
                                 const PneumaticAxisModel<Real>& told) const {
    PneumaticAxisModel<Real> m = told;
    m.valve_conductance_m3_per_s_pa *= ratio(p);
    return m;
  }

 private:
  Real ratio_ = 1;
  Real predicted_m_ = 0;
  Real travelled_m_ = 0;
  bool in_profile_ = false;
  Real sent_[LagTicks] = {};
  int head_ = 0;
};

}  // namespace servopneu::fw::control
