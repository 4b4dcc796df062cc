#include "sim/loop_step.hpp"

#include <algorithm>

namespace servopneu::sim {

LoopStep::LoopStep(SimUnit& unit, TwinHal& hal, plant::AxisModel& axis, double period_s,
                   double computation_delay_s)
    : unit_(unit),
      hal_(hal),
      axis_(axis),
      period_s_(period_s),
      delay_s_(std::min(computation_delay_s, period_s)),
      previous_(hal.actuator_command()) {}

void LoopStep::advance_twin() {
  // The sensors follow each part of the period, so the next tick reads the trajectory of
  // both commands.
  const plant::ActuatorCommand command = hal_.actuator_command();
  if (delay_s_ > 0) {
    axis_.advance(delay_s_, previous_);
    hal_.observe(axis_);
  }
  if (period_s_ - delay_s_ > 0) {
    axis_.advance(period_s_ - delay_s_, command);
    hal_.observe(axis_);
  }
  previous_ = command;
}

}  // namespace servopneu::sim
