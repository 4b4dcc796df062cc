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

void LoopStep::advance_twin_to(double time_s) {
  if (has_pending_ && pending_at_s_ <= time_s) {
    advance_held(pending_at_s_, previous_);
    previous_ = pending_;
    has_pending_ = false;
  }
  advance_held(time_s, previous_);
}

void LoopStep::advance_held(double until_s, const plant::ActuatorCommand& command) {
  // At most one period per advance, so that the sensors follow a long stall as they follow
  // any period (and the twin's sample buffer is never overwritten).
  while (axis_.state().time_s < until_s) {
    const double span_s = std::min(until_s - axis_.state().time_s, period_s_);
    axis_.advance(span_s, command);
    hal_.observe(axis_);
    if (span_s < 1e-9) break;  // below the clock's resolution: nothing left to integrate
  }
}

}  // namespace servopneu::sim
