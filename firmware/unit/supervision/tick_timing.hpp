#pragma once
// Period, jitter and missed deadlines of the control tick, measured from Hal::micros()
// at the start of each tick, and the tick's own execution time. Exposed at input
// registers 100 and up (docs/plc.md) so that a PLC or the host can watch real-time health.
#include <algorithm>
#include <cstdint>

namespace servopneu::fw::unit {

struct TickTiming {
  std::uint32_t last_period_us = 0;
  std::uint32_t min_period_us = 0;
  std::uint32_t max_period_us = 0;
  std::uint32_t max_abs_jitter_us = 0;  // |period - nominal|, worst seen
  std::uint32_t missed_deadlines = 0;   // periods longer than nominal + tolerance
  std::uint32_t last_exec_us = 0;
  std::uint32_t max_exec_us = 0;
};

class TickTimer {
 public:
  // Call first in the tick; returns the elapsed time since the previous tick (the
  // nominal period on the first call, so timers never see a bogus 0 or a wrapped value).
  std::uint32_t start(std::uint32_t now_us, std::uint32_t nominal_us, std::uint32_t tolerance_us) {
    start_us_ = now_us;
    if (!started_) {
      started_ = true;
      last_us_ = now_us;
      return nominal_us;
    }
    const std::uint32_t period = now_us - last_us_;  // wraps correctly in unsigned
    last_us_ = now_us;
    t_.last_period_us = period;
    t_.min_period_us = t_.min_period_us == 0 ? period : std::min(t_.min_period_us, period);
    t_.max_period_us = std::max(t_.max_period_us, period);
    const std::uint32_t jitter = period > nominal_us ? period - nominal_us : nominal_us - period;
    t_.max_abs_jitter_us = std::max(t_.max_abs_jitter_us, jitter);
    if (period > nominal_us + tolerance_us) t_.missed_deadlines += 1;
    return period;
  }
  void finish(std::uint32_t now_us) {
    t_.last_exec_us = now_us - start_us_;
    t_.max_exec_us = std::max(t_.max_exec_us, t_.last_exec_us);
  }
  void clear_statistics() { t_ = TickTiming{}; }
  const TickTiming& timing() const { return t_; }

 private:
  TickTiming t_{};
  std::uint32_t last_us_ = 0;
  std::uint32_t start_us_ = 0;
  bool started_ = false;
};

}  // namespace servopneu::fw::unit
