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

  double period_s() const { return period_s_; }
  double computation_delay_s() const { return delay_s_; }

 private:
  void advance_twin();

  SimUnit& unit_;
  TwinHal& hal_;
  plant::AxisModel& axis_;
  double period_s_;
  double delay_s_;
  plant::ActuatorCommand previous_;  // the command the valve holds during the delay
};

}  // namespace servopneu::sim
