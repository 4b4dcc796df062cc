#pragma once
// The second actuator kind: four 2/2 solenoid valves driven by digital outputs (the
// thesis's Darlington outputs), one bit each in the mask given to Hal::write_onoff_valves:
//   bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R.
// u > 0 fills A and exhausts B (P->A + B->R, the proportional valve's positive side),
// u < 0 the opposite, 0 closes all four (the chambers hold their air). A chamber is never
// connected to supply and exhaust at once.
// The magnitude is pulse-width modulated over a period of N ticks: the command is latched
// at the start of each period (a pulse is never cut short by a new command) and gives
// round(|u| N) on-ticks; a pulse shorter than the valve's minimum on-time is either
// stretched to it (|u| N >= min_on / 2) or dropped (below), so the valve always gets a
// pulse it can actually execute and the mean duty error stays under min_on / (2 N).
#include <cstdint>

namespace servopneu::fw::drivers {

namespace onoff {
inline constexpr std::uint8_t p_to_a = 1u << 0;
inline constexpr std::uint8_t a_to_r = 1u << 1;
inline constexpr std::uint8_t p_to_b = 1u << 2;
inline constexpr std::uint8_t b_to_r = 1u << 3;
inline constexpr std::uint8_t extend = p_to_a | b_to_r;   // towards +x
inline constexpr std::uint8_t retract = p_to_b | a_to_r;  // towards -x
inline constexpr std::uint8_t hold = 0;
}  // namespace onoff

template <typename Real = float>
struct OnOffConfig {
  std::uint8_t period_ticks = 5;  // 10 ms at 2 ms ticks (valves switch in 2-5 ms)
  std::uint8_t min_on_ticks = 2;  // shortest pulse the valve follows
  Real deadband = Real(0.02);     // |u| below this: all closed
};

template <typename Real = float>
class OnOffValves {
 public:
  explicit OnOffValves(const OnOffConfig<Real>& cfg = {}) { configure(cfg); }

  void configure(const OnOffConfig<Real>& cfg) {
    cfg_ = cfg;
    if (cfg_.period_ticks == 0) cfg_.period_ticks = 1;
    if (cfg_.min_on_ticks > cfg_.period_ticks) cfg_.min_on_ticks = cfg_.period_ticks;
    reset();
  }

  void reset() {
    tick_ = 0;
    on_ticks_ = 0;
    direction_ = onoff::hold;
  }

  // One tick: the mask to write to the valves now.
  std::uint8_t update(Real u) {
    if (tick_ == 0) latch(u);
    const std::uint8_t mask = tick_ < on_ticks_ ? direction_ : onoff::hold;
    if (++tick_ >= cfg_.period_ticks) tick_ = 0;
    return mask;
  }

  // Pulse length chosen for the present period (telemetry, tests).
  std::uint8_t on_ticks() const { return on_ticks_; }

 private:
  void latch(Real u) {
    if (!(u == u)) u = 0;  // NaN: hold
    const Real mag = u < Real(0) ? -u : u;
    direction_ = u > Real(0) ? onoff::extend : onoff::retract;
    if (mag < cfg_.deadband) {
      on_ticks_ = 0;
      return;
    }
    const Real n = (mag > Real(1) ? Real(1) : mag) * Real(cfg_.period_ticks);
    auto on = static_cast<std::uint8_t>(n + Real(0.5));
    if (on < cfg_.min_on_ticks) on = n * Real(2) >= Real(cfg_.min_on_ticks) ? cfg_.min_on_ticks : 0;
    on_ticks_ = on;
  }

  OnOffConfig<Real> cfg_{};
  std::uint8_t tick_ = 0;
  std::uint8_t on_ticks_ = 0;
  std::uint8_t direction_ = onoff::hold;
};

}  // namespace servopneu::fw::drivers
