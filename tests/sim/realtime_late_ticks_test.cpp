// The real-time twin on a loaded host: the piston does not wait for a late tick. On a
// board the axis goes on moving while a tick is late or a period is skipped, so the
// distance between two readings always matches the time the unit measured between them.
// The twin must keep that (its time follows the wall clock), or a tick that wakes late
// reads a full period of motion in a fraction of one and the plausibility monitor faults a
// healthy axis (0x7305, seen under CI load).
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <thread>

#include "firmware/unit/plc/cia402_master.hpp"
#include "sim/realtime_twin.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

using fw::unit::Cia402Master;
using fw::unit::MasterProgress;
using fw::unit::MasterSetPoint;

TEST(RealtimeTwinLateTicks, TheTwinKeepsTheWallClockWhenTicksAreLateOrSkipped) {
  RealtimeTwin twin(default_closed_loop_scenario({}));
  Cia402Master master;
  bool enabled = false, moving = false;
  std::uint32_t ticks = 0, faulted_at = 0;
  std::uint16_t error_code = 0;
  // The unit's clock (micros at the tick's start) minus the twin's time at that tick:
  // constant when the twin follows the wall clock.
  double first_offset_s = NAN, worst_drift_s = 0;
  MasterSetPoint far;
  far.target_position_nm = 20'000'000;  // 80 mm of travel from the built-in 100 mm
  twin.set_tick_hook([&](SimUnit& unit) {
    ++ticks;
    const auto& snapshot = unit.snapshot();
    const double offset_s =
        static_cast<double>(snapshot.time_us) * 1e-6 - twin.axis().state().time_s;
    if (std::isnan(first_offset_s)) first_offset_s = offset_s;
    worst_drift_s = std::max(worst_drift_s, std::fabs(offset_s - first_offset_s));
    if (snapshot.statusword & fw::unit::sw::fault) {
      if (faulted_at == 0) faulted_at = ticks;
      error_code = static_cast<std::uint16_t>(snapshot.error_code);
      return;
    }
    fw::unit::PlcObjects plc = unit.plc();
    if (!enabled) {
      enabled = master.enable(snapshot.statusword, plc) == MasterProgress::done;
    } else if (!moving) {
      moving = master.move(snapshot.statusword, far, plc) == MasterProgress::done;
    }
    unit.set_plc(plc);
    // A host busy elsewhere: every fourth tick overruns its period, so the loop skips one.
    if (ticks % 4 == 0) std::this_thread::sleep_for(std::chrono::microseconds(2600));
  });
  std::atomic<bool> never{false};
  twin.run(never, 1.2);
  EXPECT_TRUE(moving);
  EXPECT_EQ(faulted_at, 0u) << "fault 0x" << std::hex << error_code << std::dec << " at tick "
                            << faulted_at << " of " << ticks;
  EXPECT_LT(twin.axis().state().x_m, 0.09);       // it did move towards the far target
  EXPECT_GT(twin.stats().missed_deadlines, 50u);  // the stalls did make the loop skip
  // A tick reads the twin within the clock's microsecond and the time its own start takes.
  EXPECT_LT(worst_drift_s, 0.5e-3) << "the twin fell behind the wall clock";
}

}  // namespace
}  // namespace servopneu::sim
