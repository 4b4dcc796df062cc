#pragma once
// Fine positioning by valve pulses (product law, product_smc.hpp): the last counts are
// taken with short push-pull pulses of the valve instead of a continuous command.
//
// Why: near the target the piston sticks. A continuous command (the end-game's creep)
// raises the chamber force until the seal breaks away at static friction; the force
// stored above Coulomb friction then stays in the chambers and carries the piston on, a
// lurch of tens of counts on a light axis, faster than a 2 ms loop through a 100 Hz spool
// can vent it. A pulse pair instead opens the valve towards the target for pulse_s and
// then as long the other way: the air let in is let out again, the chamber force rises
// above the breakaway force only for a few milliseconds and returns to where it was, so
// the piston moves a short, repeatable distance and sticks again with no force stored.
// Between pulses the valve is at its closed centre and the piston comes to rest.
//
// The pulse's amplitude (beyond the spool overlap, which the caller adds) adapts to the
// axis: a pulse that moved the piston too little grows the next one (grow), a pulse that
// carried it past the target by more than a count shrinks it (shrink). The amplitude is
// kept from one move to the next (the axis's friction and valve do not change between
// moves); reset() starts again from amplitude_start.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct FinePulseParams {
  // Off by default: on the product grids the pulses passed fewer moves than the end-game's
  // creep with the breakaway brake (docs/product-law-log.md, "Pulse fine positioning").
  bool enabled = false;
  // The pulses act within this many counts of the target (and within the end-game's
  // near_band); beyond, the end-game's creep brings the piston in.
  Real band_counts = Real(1.5);
  Real pulse_s = Real(0.004);          // length of each half of the pulse pair
  Real pull_ratio = Real(0);           // the back half's amplitude over the push's
  Real settle_s = Real(0.01);          // at rest this long before the next pulse
  Real amplitude_start = Real(0.005);  // first push, beyond the overlap
  Real amplitude_min = Real(0.001);
  Real amplitude_max = Real(0.5);
  // Factor after a pulse that moved the piston less than a count, or less than aim times
  // the error it started from (a pulse pair should take a good part of the way).
  Real grow = Real(2);
  Real aim = Real(0);
  Real shrink = Real(0.6);  // factor after a pulse that carried it over by more than a count
};

template <typename Real>
constexpr bool valid(const FinePulseParams<Real>& p) {
  return p.band_counts >= Real(0) && p.band_counts < Real(1e6) && p.pulse_s > Real(0) &&
         p.pulse_s < Real(1) && p.pull_ratio >= Real(0) && p.pull_ratio <= Real(2) &&
         p.settle_s >= Real(0) && p.settle_s < Real(10) && p.amplitude_min > Real(0) &&
         p.amplitude_min <= p.amplitude_start && p.amplitude_start <= p.amplitude_max &&
         p.amplitude_max <= Real(1) && p.grow >= Real(1) && p.grow < Real(10) && p.aim >= Real(0) &&
         p.aim <= Real(1) && p.shrink > Real(0) && p.shrink <= Real(1);
}

template <typename Real = float>
class FinePulse {
 public:
  void reset() {
    stop();
    amplitude_ = -1;
  }

  // Ends a pulse train (the demand moves again, the error left the band, the hold took
  // over): the next train starts with a settle phase; the amplitude is kept.
  void stop() {
    phase_ = Phase::settle;
    timer_s_ = 0;
    pulsed_ = false;
    command_ = 0;
  }

  // One tick while the fine positioning owns the valve. e_m: target - position (from the
  // reading's count middle), v_m_s: speed estimate, count_m: the sensor's count,
  // rest_speed_m_s: below it the piston is at rest.
  void update(const FinePulseParams<Real>& p, Real e_m, Real v_m_s, Real count_m,
              Real rest_speed_m_s, Real dt_s) {
    if (amplitude_ < Real(0)) amplitude_ = p.amplitude_start;
    command_ = 0;
    const Real half_s = p.pulse_s - Real(1e-3) * dt_s;  // a whole number of ticks
    switch (phase_) {
      case Phase::settle:
        timer_s_ = std::fabs(v_m_s) <= rest_speed_m_s ? timer_s_ + dt_s : Real(0);
        if (timer_s_ < p.settle_s) return;
        if (pulsed_) adapt(p, e_m, count_m);
        direction_ = sign(e_m);
        e_before_m_ = e_m;
        pulsed_ = true;
        phase_ = Phase::push;
        timer_s_ = 0;
        [[fallthrough]];
      case Phase::push:
        command_ = direction_ * amplitude_;
        timer_s_ += dt_s;
        if (timer_s_ >= half_s) {
          phase_ = Phase::pull;
          timer_s_ = 0;
        }
        return;
      case Phase::pull:
        command_ = -direction_ * amplitude_ * p.pull_ratio;
        timer_s_ += dt_s;
        if (timer_s_ >= half_s) {
          phase_ = Phase::settle;
          timer_s_ = 0;
        }
        return;
    }
  }

  // The command beyond the overlap this tick (signed; 0 between pulses).
  Real command() const { return command_; }
  Real amplitude() const { return amplitude_; }
  bool pulsing() const { return phase_ != Phase::settle; }

 private:
  enum class Phase { settle, push, pull };

  // The last pulse's outcome sizes the next one.
  void adapt(const FinePulseParams<Real>& p, Real e_m, Real count_m) {
    const Real moved_m = std::fabs(e_before_m_ - e_m);
    const bool overshot = e_m * direction_ < -count_m;
    if (overshot)
      amplitude_ *= p.shrink;
    else if (moved_m < count_m || moved_m < p.aim * std::fabs(e_before_m_))
      amplitude_ *= p.grow;
    amplitude_ = clamp(amplitude_, p.amplitude_min, p.amplitude_max);
  }

  Phase phase_ = Phase::settle;
  Real timer_s_ = 0;
  Real amplitude_ = -1;  // < 0: not yet set from the parameters
  Real direction_ = 0;
  Real e_before_m_ = 0;
  Real command_ = 0;
  bool pulsed_ = false;
};

}  // namespace servopneu::fw::control
