#pragma once
// Breakaway pulse of the product law's end-game (product_smc.hpp): when a piston that rested
// near the target breaks away, one reverse valve pulse takes back the force stored above
// Coulomb friction before it carries the piston past.
//
// Why (docs/product-law-log.md, "Breakaway pulse"): near the target the creep builds the force in
// pre-sliding until the seal lets go at static friction; the excess over Coulomb friction,
// stored in the air springs, then lurches the light axes 0.4-0.5 mm in about 10 ms (dsnu25,
// 0 kg, 7 bar: 109.937 -> 110.43 mm on a 10 mm move to 110 mm). The breakaway brake
// (smc_endgame.hpp) is proportional to the speed estimate, which is a few mm/s when the
// lurch starts, so its command stays within the spool's overlap until the lurch is nearly
// over, and the hold closes the valve as the reading passes the target. A pulse of fixed
// amplitude beyond the overlap, sent the tick the speed estimate says the seal broke free
// and kept through the hold, reaches the chambers one spool lag later. Its length is sized
// from the model: the force it takes back, force_fraction * friction_n (the excess of static
// over Coulomb friction, about 0.3 of it on the reference seals), over the force rate
// K_q * amplitude the valve gives there.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct BreakawayPulseParams {
  // On by default: with and without pressure sensors it passed 24 more of the 6,432 runs of
  // the four product grids (docs/product-law-log.md, "Breakaway pulse").
  bool enabled = true;
  // The speed estimate above which a piston that rested has broken away; above the
  // pre-sliding creep and a count's step in the speed estimate (5 mm/s), below the
  // lurch's (50-80 mm/s).
  Real trigger_speed_m_s = Real(0.015);
  // Lowered by this many of the sensor's counts per tick (trigger_speed minus
  // allowance * count / dt, breakaway_trigger_speed()): a coarse count makes the speed
  // estimate trail a lurch's start, and the 10 ms lurch of a light axis was seen a tick
  // late. 1.4 (since 2026-12-24): 8 mm/s with the 0.01 mm encoder (full grids 86.1 ->
  // 86.4 % pass, serve's hundred moves offline 1404 -> 1459 of 1600), 14.3 mm/s with the
  // 1 um transducer, where 8 mm/s ended more moves in a limit cycle (docs/product-law-log.md,
  // "The PLC's hundred moves"). 0: trigger_speed for every sensor.
  Real trigger_count_allowance = Real(1.4);
  // Only within this error: farther off, a lurch towards the target is progress, and
  // pulses there turn the approach into a crawl of small breakaways.
  Real band_m = Real(0.0005);
  Real force_fraction = Real(0.3);  // force taken back, as a fraction of model.friction_n
  Real amplitude = Real(0.1);       // command beyond the overlap compensation, -
  Real max_s = Real(0.01);          // bound of the pulse's length, s
  // Also during a profile slower than this (a move of a few counts to a few tenths of a
  // millimetre, from rest), within near_band: such a move's lurch starts while its short
  // profile still runs (docs/product-law-log.md, "The PLC's hundred moves"). 0: only after
  // the profile.
  Real profile_speed_m_s = Real(0);
  // The breakaway is judged by the side the error had while the piston rested, not by the
  // error when the speed estimate passes trigger_speed: a piston that rested a count or two
  // short has crossed the target by then (the estimate needs a tick or two), and a pulse
  // asked "towards the target" only never came for the small moves' lurches (0.02 mm move
  // on serve's axis: rested at +18 um, crossed at 0.042 s, the estimate at 30 mm/s at 0.044 s
  // with the error 65 um the other way; docs/product-law-log.md, "The PLC's hundred moves").
  bool side_from_rest = false;
};

template <typename Real>
constexpr bool valid(const BreakawayPulseParams<Real>& p) {
  return p.trigger_speed_m_s >= Real(0) && p.trigger_speed_m_s < Real(10) && p.band_m >= Real(0) &&
         p.band_m < Real(10) && p.force_fraction >= Real(0) && p.force_fraction <= Real(10) &&
         p.amplitude >= Real(0) && p.amplitude <= Real(1) && p.max_s >= Real(0) &&
         p.max_s <= Real(1) && p.profile_speed_m_s >= Real(0) && p.profile_speed_m_s < Real(10) &&
         p.trigger_count_allowance >= Real(0) && p.trigger_count_allowance < Real(100);
}

// The trigger for a sensor of count_m at the tick dt_s (trigger_count_allowance), at least 0.
template <typename Real>
constexpr Real breakaway_trigger_speed(const BreakawayPulseParams<Real>& p, Real count_m,
                                       Real dt_s) {
  const Real lowered = dt_s > Real(0)
                           ? p.trigger_speed_m_s - p.trigger_count_allowance * count_m / dt_s
                           : p.trigger_speed_m_s;
  return lowered > Real(0) ? lowered : Real(0);
}

// Whether the pulse watches this tick: after the profile near the target (the end-game's
// condition), or during a slow profile near it (profile_speed_m_s).
template <typename Real>
constexpr bool breakaway_pulse_active(const BreakawayPulseParams<Real>& p, bool near_target_at_rest,
                                      bool endgame_enabled, Real demand_speed_m_s, Real e_m,
                                      Real near_band_m) {
  if (near_target_at_rest) return true;
  const Real speed = magnitude(demand_speed_m_s);
  const Real error = magnitude(e_m);
  return endgame_enabled && p.profile_speed_m_s > Real(0) && speed <= p.profile_speed_m_s &&
         error <= near_band_m;
}

template <typename Real = float>
class BreakawayPulse {
 public:
  void reset() {
    armed_ = false;
    remaining_s_ = 0;
    direction_ = 0;
    rest_side_ = 0;
  }

  // One tick. active: the end-game acts (the profile has ended, the error within near_band);
  // e_m the error from the reading, v_m_s the speed estimate; force_rate_n_s the model's K_q at the
  // piston (per unit command beyond the overlap); friction_n the model's seal friction.
  void update(const BreakawayPulseParams<Real>& p, bool active, Real e_m, Real v_m_s,
              Real rest_speed_m_s, Real force_rate_n_s, Real friction_n, Real dt_s) {
    if (!p.enabled || !active) {
      reset();
      return;
    }
    if (remaining_s_ > Real(0)) {
      remaining_s_ -= dt_s;
      if (remaining_s_ <= Real(0)) remaining_s_ = 0;
      return;
    }
    if (std::fabs(v_m_s) <= rest_speed_m_s) {
      armed_ = true;  // at rest: the next breakaway is a stick-slip lurch
      rest_side_ = sign(e_m);
      return;
    }
    // A breakaway towards the target (a count's jitter back and forth is none: a pulse
    // towards the target would itself break the seal free).
    const Real side = p.side_from_rest ? rest_side_ : e_m;
    const bool towards = side * v_m_s > Real(0) && std::fabs(e_m) <= p.band_m;
    if (!armed_ || !towards || !(std::fabs(v_m_s) > p.trigger_speed_m_s) ||
        !(force_rate_n_s > Real(0)) || !(p.amplitude > Real(0)))
      return;
    armed_ = false;  // one pulse per breakaway
    direction_ = v_m_s > Real(0) ? Real(-1) : Real(1);
    const Real length_s = p.force_fraction * friction_n / (force_rate_n_s * p.amplitude);
    remaining_s_ = clamp(length_s, Real(0), p.max_s);
  }

  bool pulsing() const { return remaining_s_ > Real(0); }
  // The pulse's command beyond the overlap (0 when not pulsing).
  Real command(const BreakawayPulseParams<Real>& p) const {
    return pulsing() ? direction_ * p.amplitude : Real(0);
  }

 private:
  bool armed_ = false;
  Real remaining_s_ = 0;
  Real direction_ = 0;
  Real rest_side_ = 0;  // sign of the error while the piston last rested (side_from_rest)
};

}  // namespace servopneu::fw::control
