#pragma once
// The real-time twin: the positioning unit ticks every period of wall clock, on absolute
// deadlines, with the physics twin following the wall clock (sim/loop_step.hpp tick_at:
// the computation delay as in the offline closed loop; a late or skipped tick finds the
// piston where it is by then). The unit's clock is the wall clock, so the jitter it
// reports (input registers 100+) is the host's real jitter.
// Host links (Modbus, the operating window) attach through the tick hook, which runs on
// the tick thread right after each unit tick and must never block.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

#include "plant/axis_model.hpp"
#include "sim/loop_step.hpp"
#include "sim/scenario.hpp"
#include "sim/twin_hal.hpp"
#include "sim/unit_setup.hpp"

namespace servopneu::sim {

struct RealtimeStats {
  std::uint64_t ticks = 0;
  std::uint64_t missed_deadlines = 0;  // a tick that started a whole period late or more
  double jitter_p50_us = 0;            // lateness of the tick start against its absolute deadline
  double jitter_p99_us = 0;
  double jitter_p999_us = 0;
  double jitter_max_us = 0;
  double exec_max_us = 0;  // the tick's own work (unit + twin + hook)
  bool realtime_priority = false;
  std::uint64_t locked_memory_kb = 0;  // VmLck of the process at the end of the run
};

class RealtimeTwin {
 public:
  using TickHook = std::function<void(SimUnit&)>;

  explicit RealtimeTwin(const Scenario& scenario);
  ~RealtimeTwin();

  SimUnit& unit() { return *unit_; }
  const plant::AxisModel& axis() const { return axis_; }
  void set_tick_hook(TickHook hook) { hook_ = std::move(hook); }

  // Locks the memory the tick works in, so that no tick waits for a page to come back
  // from swap: a pre-faulted reserve of this thread's stack and everything mapped now (the
  // code, the heap holding the unit and the twin). Only what is mapped now (MCL_CURRENT,
  // no MCL_FUTURE): threads started later, the host links' (their stacks, their malloc
  // arenas of 64 MB each), stay unlocked; locking those as well locked over 1 GB with
  // eight Modbus clients. Call on the tick thread before the host links start their
  // threads; false where the host refuses (then run() runs unlocked, as reported).
  bool lock_memory();
  // Runs the tick loop on the calling thread until `stop` turns true or duration_s of
  // wall clock have passed (0 = no limit). Asks for SCHED_FIFO and, unless lock_memory()
  // was called, locks memory now; runs without them (reported in the stats) where the
  // host refuses.
  void run(const std::atomic<bool>& stop, double duration_s);
  // The loop's timing figures; call after run() has returned.
  RealtimeStats stats() const;

 private:
  class WallClockHal;

  Scenario scenario_;
  plant::AxisModel axis_;
  std::unique_ptr<WallClockHal> hal_;
  std::unique_ptr<SimUnit> unit_;
  std::unique_ptr<LoopStep> step_;  // the same period as the offline closed loop's
  TickHook hook_;
  // Lateness histogram, 1 us bins up to 100 ms (fixed memory: the loop never allocates).
  static constexpr std::size_t kHistogramBins = 100'000;
  std::unique_ptr<std::array<std::uint32_t, kHistogramBins>> lateness_histogram_;
  std::atomic<std::uint64_t> ticks_{0};
  std::atomic<std::uint64_t> missed_{0};
  double exec_max_us_ = 0;
  double lateness_max_us_ = 0;
  bool realtime_priority_ = false;
  bool lock_tried_ = false;
  bool memory_locked_ = false;
  std::uint64_t locked_memory_kb_ = 0;
};

}  // namespace servopneu::sim
