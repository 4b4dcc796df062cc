#pragma once
// The unit's second actuator: the law's command u in [-1, 1] (written for a proportional
// valve: + extends, - retracts, |u| the flow) turned into the states of the four 2/2 on/off
// valves (mask bits: firmware/drivers/onoff_valves.hpp). Pulse-width modulation over a
// period of period_ticks control ticks: the command is latched at the start of each period
// (a pulse is never cut short or reversed by a new command) and sets how many ticks of the
// period each valve is open.
//
// Two schemes (the on/off valve literature's "multi-mode" PWM: Hodgson et al. 2015, Le et
// al.; the 3-mode one is Noritsugu's classic PWM):
//   pwm        three modes: extend (P->A + B->R), hold (all closed), retract (P->B + A->R);
//              |u| is the share of the period in the full mode, the rest holds.
//   multimode  five modes: between hold and the full mode a slow mode opens one valve only
//              (about half the force rate). |u| below slow_fraction pulses the slow mode with
//              duty |u| / slow_fraction; above, the period is split between the full mode
//              and the slow mode, so the mean flow still follows |u| but the smallest pulse
//              moves half the air: finer steps near the target. Which single valve makes
//              the slow mode: the one with the larger pressure drop across it (filling the
//              chamber far below supply, or exhausting the one far above the atmosphere),
//              when the chamber pressures are measured, so the mean pressure stays near
//              mid-range; without pressure sensors fill and exhaust alternate per pulse.
//
// Pulses the valve cannot follow are not sent: a pulse (or a gap between two pulses of one
// valve) shorter than the minimum pulse (the valve's switching time, min_pulse_us, in
// ticks rounded up) is stretched to it when at least half as long, else dropped (or the
// gap closed). What a period's pulse lacks or exceeds against the command is carried into
// the next period of the same mode (error feedback, as a sigma-delta modulator does), so a
// small command that no single period could execute still gives the minimum pulse every
// few periods and the mean duty follows |u| down to the dead zone; the carry is cleared
// when the mode changes (another direction, hold, or the other region of multimode).
// |u| below dead_zone holds (all closed: the chambers keep their air). Never opens a
// chamber to supply and exhaust at once. No heap, fixed-size state.
#include <cstdint>

#include "firmware/drivers/onoff_valves.hpp"

namespace servopneu::fw::drivers {

// Which actuator the unit drives (holding actuator_kind).
enum class ActuatorKind : std::uint8_t { proportional = 0, onoff = 1 };
enum class OnOffScheme : std::uint8_t { pwm = 0, multimode = 1 };

template <typename Real = float>
struct OnOffModulatorConfig {
  OnOffScheme scheme = OnOffScheme::multimode;
  std::int32_t period_ticks = 5;     // 10 ms at 2 ms ticks (100 Hz, fast 2/2 valves)
  std::int32_t min_pulse_us = 2000;  // shortest opening the valve follows (its switching time)
  Real dead_zone = Real(0.02);       // |u| below this: all closed
  Real slow_fraction = Real(0.5);    // multimode: |u| at which the slow mode is fully on
};

// The unit's actuator selection with the on/off modulator's settings (the drivers block).
template <typename Real = float>
struct ActuatorConfig {
  ActuatorKind kind = ActuatorKind::proportional;
  OnOffModulatorConfig<Real> onoff{};
};

// Chamber pressures (absolute) for the slow mode's choice; valid = false without sensors.
template <typename Real = float>
struct OnOffPressures {
  bool valid = false;
  Real pa_pa = 0;
  Real pb_pa = 0;
  Real supply_pa = 0;
  Real atmospheric_pa = 0;
};

template <typename Real = float>
class OnOffModulator {
 public:
  OnOffModulator() { configure({}, 2000); }

  // cycle_us: the tick the unit runs at, which turns min_pulse_us into ticks.
  void configure(const OnOffModulatorConfig<Real>& cfg, std::uint32_t cycle_us) {
    cfg_ = cfg;
    period_ = cfg.period_ticks < 1 ? 1 : (cfg.period_ticks > 255 ? 255 : cfg.period_ticks);
    const std::uint32_t tick = cycle_us == 0 ? 1 : cycle_us;
    const std::uint32_t min_us = cfg.min_pulse_us < 0 ? 0u : std::uint32_t(cfg.min_pulse_us);
    const std::uint32_t min_ticks = (min_us + tick - 1) / tick;
    min_pulse_ =
        static_cast<std::int32_t>(min_ticks > std::uint32_t(period_) ? period_ : min_ticks);
    reset();
  }

  // The next tick starts a new period (the safe state acts at once, not at a period's end).
  void reset() {
    tick_ = 0;
    primary_ticks_ = 0;
    primary_ = onoff::hold;
    secondary_ = onoff::hold;
    carry_ = 0;
    carry_mode_ = onoff::hold;
  }

  // One tick: the mask to write to the valves now.
  std::uint8_t update(Real u, const OnOffPressures<Real>& p = {}) {
    if (tick_ == 0) latch(u, p);
    const std::uint8_t mask = tick_ < primary_ticks_ ? primary_ : secondary_;
    if (++tick_ >= period_) tick_ = 0;
    return mask;
  }

  // The period's plan (telemetry, tests): ticks of the first mode, the two modes.
  std::int32_t primary_ticks() const { return primary_ticks_; }
  std::uint8_t primary_mode() const { return primary_; }
  std::uint8_t secondary_mode() const { return secondary_; }
  std::int32_t period_ticks() const { return period_; }
  std::int32_t min_pulse_ticks() const { return min_pulse_; }

 private:
  // The ticks of a pulse of `wanted` ticks (plus what earlier periods of the same mode
  // owe) that the valve can execute: at least min_pulse_ long (stretched from half of it,
  // dropped below), leaving no shorter gap either; the difference is carried on.
  std::int32_t executable(Real wanted, std::uint8_t mode) {
    if (mode != carry_mode_) carry_ = 0;
    carry_mode_ = mode;
    const Real ideal = wanted + carry_;
    const std::int32_t on = executable_ticks(ideal);
    carry_ = ideal - Real(on);
    // A command that changes within one mode must not wind the carry up.
    const Real bound = Real(min_pulse_ > 1 ? min_pulse_ : 1);
    carry_ = carry_ > bound ? bound : (carry_ < -bound ? -bound : carry_);
    return on;
  }
  std::int32_t executable_ticks(Real ideal) const {
    if (!(ideal > Real(0))) return 0;
    auto on = static_cast<std::int32_t>(ideal + Real(0.5));
    if (on > period_) on = period_;
    if (on > 0 && on < min_pulse_) on = ideal * Real(2) >= Real(min_pulse_) ? min_pulse_ : 0;
    const std::int32_t gap = period_ - on;
    if (gap > 0 && gap < min_pulse_) on = gap * 2 >= min_pulse_ ? period_ - min_pulse_ : period_;
    return on;
  }

  // The single valve of the slow mode in the direction of `full`.
  std::uint8_t slow_mode(bool extend, const OnOffPressures<Real>& p) {
    const std::uint8_t fill = extend ? onoff::p_to_a : onoff::p_to_b;
    const std::uint8_t exhaust = extend ? onoff::b_to_r : onoff::a_to_r;
    if (p.valid) {
      const Real filled = extend ? p.pa_pa : p.pb_pa;
      const Real exhausted = extend ? p.pb_pa : p.pa_pa;
      return p.supply_pa - filled >= exhausted - p.atmospheric_pa ? fill : exhaust;
    }
    alternate_ = !alternate_;
    return alternate_ ? fill : exhaust;
  }

  void latch(Real u, const OnOffPressures<Real>& p) {
    primary_ticks_ = 0;
    primary_ = onoff::hold;
    secondary_ = onoff::hold;
    if (!(u == u) || !(u > cfg_.dead_zone || -u > cfg_.dead_zone)) {  // NaN or dead zone
      carry_mode_ = onoff::hold;
      carry_ = 0;
      return;
    }
    const bool extend = u > Real(0);
    const Real mag = extend ? u : -u;
    const Real m = mag > Real(1) ? Real(1) : mag;
    const std::uint8_t full = extend ? onoff::extend : onoff::retract;
    const Real n = Real(period_);
    const Real b = cfg_.slow_fraction;
    if (cfg_.scheme != OnOffScheme::multimode || !(b > Real(0) && b < Real(1))) {
      primary_ = full;
      primary_ticks_ = executable(m * n, full);
      return;
    }
    const std::uint8_t slow = slow_mode(extend, p);
    if (m < b) {  // the slow mode pulsed against hold
      primary_ = slow;
      // Both single valves of a direction are one mode for the carry (they alternate).
      primary_ticks_ = executable(m / b * n, static_cast<std::uint8_t>(full | 0x10u));
      if (primary_ticks_ == 0) primary_ = onoff::hold;
      return;
    }
    // The full mode for part of the period, the slow mode for the rest: the slow mode's
    // valve stays open all period, the other one pulses.
    primary_ = full;
    secondary_ = slow;
    primary_ticks_ = executable((m - b) / (Real(1) - b) * n, full);
  }

  OnOffModulatorConfig<Real> cfg_{};
  std::int32_t period_ = 1;
  std::int32_t min_pulse_ = 0;
  std::int32_t tick_ = 0;
  std::int32_t primary_ticks_ = 0;
  std::uint8_t primary_ = onoff::hold;
  std::uint8_t secondary_ = onoff::hold;
  bool alternate_ = false;
  Real carry_ = 0;  // ticks owed (+) or given in excess (-) to the mode carry_mode_
  std::uint8_t carry_mode_ = onoff::hold;
};

}  // namespace servopneu::fw::drivers
