#pragma once
// One control period of the unit and the twin in lockstep, the one step both the offline
// closed loop (sim/closed_loop.cpp) and the real-time twin (sim/realtime_twin.cpp) run:
//   1. the PLC's objects come in (before_tick: the virtual PLC writes them; under serve the
//      Modbus mailbox has written them between periods),
//   2. the unit ticks on what the sensors delivered over the last period (TwinHal),
//   3. after_tick sees the tick's outputs before the twin moves (a trace row, the host links),
//   4. the twin integrates the period: the previous valve command is still held for the
//      computation delay (controller.computation_delay_ms, from reading the sensors to the
//      valve command), the new one for the rest of the period.
// The real-time twin uses tick_at() instead: there a tick may start late, or a period may
// be skipped, and the piston does not wait for the unit, so the twin first moves on to the
// tick's instant on the wall clock and the unit reads where the piston is then.
#include <algorithm>

#include "plant/axis_model.hpp"
#include "sim/twin_hal.hpp"
#include "sim/unit_setup.hpp"

namespace servopneu::sim {

class LoopStep {
 public:
  // `hal` has been powered up on `axis`: the valve holds what it holds at power-up until
  // the first delayed command reaches it. A delay beyond the period is one period.
  LoopStep(SimUnit& unit, TwinHal& hal, plant::AxisModel& axis, double period_s,
           double computation_delay_s);

  template <typename BeforeTick, typename AfterTick>
  void operator()(BeforeTick&& before_tick, AfterTick&& after_tick) {
    before_tick(unit_);
    unit_.tick(hal_);
    after_tick(unit_);
    advance_twin();
  }

  // The real-time twin's step: the twin moves on to `time_s` (this tick's instant of wall
  // clock on the twin's time axis) under what the valve holds, then the unit ticks. Its new
  // command reaches the valve computation_delay_s after the tick, as in operator().
  template <typename BeforeTick, typename AfterTick>
  void tick_at(double time_s, BeforeTick&& before_tick, AfterTick&& after_tick) {
    advance_twin_to(time_s);
    before_tick(unit_);
    unit_.tick(hal_);
    after_tick(unit_);
    pending_ = hal_.actuator_command();
    pending_at_s_ = std::max(time_s, axis_.state().time_s) + delay_s_;
    has_pending_ = true;
  }

  double period_s() const { return period_s_; }
  double computation_delay_s() const { return delay_s_; }

 private:
  void advance_twin();
  void advance_twin_to(double time_s);
  void advance_held(double until_s, const plant::ActuatorCommand& command);

  SimUnit& unit_;
  TwinHal& hal_;
  plant::AxisModel& axis_;
  double period_s_;
  double delay_s_;
  plant::ActuatorCommand previous_;  // the command the valve holds during the delay
  // tick_at(): the last tick's command and the twin time at which the valve takes it.
  plant::ActuatorCommand pending_;
  double pending_at_s_ = 0;
  bool has_pending_ = false;
};

}  // namespace servopneu::sim
