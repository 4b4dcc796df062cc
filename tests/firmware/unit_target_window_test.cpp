// The exact-stop window (0x6067) is inclusive: a reading exactly one window away from the
// target is inside it. With a window of one encoder count (10 um, what `serve` and the
// scenarios start with) the float difference of the two positions used to come out a few
// nanometres above 10 um for about a quarter of the targets, and target reached (bit 10)
// never rose while the piston sat one count below such a target.
#include <gtest/gtest.h>

#include <cstdint>

#include "tests/firmware/unit_test_bench.hpp"

namespace {

using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

constexpr std::int32_t kCountNm = 10'000;

// The piston blocked `offset_nm` from `target_nm`; the unit moves there (one count) and
// judges the window for 100 ms.
bool reached_with_piston_at(std::int32_t target_nm, std::int32_t offset_nm) {
  UnitBench<> b;
  b.axis.x_m = (target_nm + offset_nm) * 1e-9;
  b.axis.stuck = true;
  b.write32(10, kCountNm);  // position window: one count
  b.write(12, {10});        // for 10 ms
  if (!b.enable()) return false;
  b.move(target_nm);
  b.run_ms(100);
  return b.status(sw::target_reached);
}

TEST(TargetWindow, AReadingOneCountBelowTheTargetIsInsideAOneCountWindow) {
  // 24.94 mm and 155.01 mm: targets where the float difference rounds above 10 um.
  for (const std::int32_t target_nm : {24'940'000, 155'010'000, 100'000'000, 189'990'000}) {
    // The piston half a count below the target: the floor-counting encoder reads one count
    // below it.
    EXPECT_TRUE(reached_with_piston_at(target_nm, -kCountNm / 2)) << target_nm << " nm";
  }
}

TEST(TargetWindow, AReadingTwoCountsOffIsOutsideAOneCountWindow) {
  for (const std::int32_t target_nm : {24'940'000, 155'010'000})
    EXPECT_FALSE(reached_with_piston_at(target_nm, -3 * kCountNm / 2)) << target_nm << " nm";
}

}  // namespace
