// The hold trim (smc_hold_trim.hpp): in the end-game's hold, a small force rate back onto
// the target's count while a piston at rest reads one count off, within the hold.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_hold_trim.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::test::reading;

constexpr float kDt = 0.002f;
constexpr float kEnter = 0.5f;  // the hold's bands (smc_endgame.hpp defaults)
constexpr float kExit = 1.2f;

TEST(ProductSmcHoldTrim, ForceRateTowardsTheTargetOnlyOffTheCountWithinTheHold) {
  c::HoldTrimParams<float> p;
  ASSERT_TRUE(p.enabled);
  c::HoldTrim<float> t;
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 1.0f, kEnter, kExit, true, kDt), p.force_rate_n_s);    // short
  EXPECT_FLOAT_EQ(t.rate_n_s(p, -1.0f, kEnter, kExit, true, kDt), -p.force_rate_n_s);  // past
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 0.0f, kEnter, kExit, true, kDt), 0.0f);  // on the count
  // The incremental encoder's hold readings, half a count either side (a rounding over):
  // on the count.
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 0.5000001f, kEnter, kExit, true, kDt), 0.0f);
  EXPECT_FLOAT_EQ(t.rate_n_s(p, -0.5000001f, kEnter, kExit, true, kDt), 0.0f);
  // Beyond the hold's exit (a piston the end-game holds while it still runs in), moving, or
  // a non-finite error: nothing.
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 1.5f, kEnter, kExit, true, kDt), 0.0f);
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 1.0f, kEnter, kExit, false, kDt), 0.0f);
  EXPECT_FLOAT_EQ(t.rate_n_s(p, std::numeric_limits<float>::quiet_NaN(), kEnter, kExit, true, kDt),
                  0.0f);
  p.enabled = false;
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 1.0f, kEnter, kExit, true, kDt), 0.0f);
}

TEST(ProductSmcHoldTrim, BuildsAtMostMaxForcePerExcursion) {
  c::HoldTrimParams<float> p;
  p.force_rate_n_s = 5.0f;
  p.max_force_n = 1.0f;  // 0.2 s of it: 100 ticks
  c::HoldTrim<float> t;
  int ticks = 0;
  while (t.rate_n_s(p, 1.0f, kEnter, kExit, true, kDt) != 0.0f && ticks < 1000) ++ticks;
  EXPECT_NEAR(ticks, 100, 1);
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 1.0f, kEnter, kExit, true, kDt), 0.0f);  // stays spent
  // Back on the count: the next excursion has its own.
  EXPECT_FLOAT_EQ(t.rate_n_s(p, 0.0f, kEnter, kExit, true, kDt), 0.0f);
  EXPECT_FLOAT_EQ(t.rate_n_s(p, -1.0f, kEnter, kExit, true, kDt), -5.0f);
}

// The law in its hold with the 1 um absolute transducer (rounding: the reading's middle is
// the reading) and with the 0.01 mm incremental encoder.
c::ProductSmc<float> held_law(bool trim, float count_m, float reading_offset_counts) {
  c::ProductSmc<float> law;
  law.params().hold_trim.enabled = trim;
  law.params().endgame.count_m = count_m;
  law.params().endgame.reading_offset_counts = reading_offset_counts;
  return law;
}

TEST(ProductSmc, HoldTrimSendsItsForceRateWhenTheAbsoluteReadingLeavesTheCount) {
  const float count = 1e-6f;
  const float target = 0.1f;
  for (const bool on : {false, true}) {
    c::ProductSmc<float> law = held_law(on, count, 0.0f);
    for (int i = 0; i < 200; ++i) law.update(reading(target, target));
    ASSERT_TRUE(law.signals().holding);
    ASSERT_FLOAT_EQ(law.update(reading(target, target)), 0.0f);  // on the count: closed centre
    // Crept one count past the target (the leakage's drift), still in the hold.
    const float u = law.update(reading(target + count, target));
    ASSERT_TRUE(law.signals().holding);
    if (!on) {
      EXPECT_FLOAT_EQ(u, 0.0f);
      continue;
    }
    // The force rate towards the target through the model's K_q, beyond the overlap.
    const auto& p = law.params();
    const auto g = c::scheduled_gains(p.schedule, p.model, target);
    const float expected = -(p.hold_trim.force_rate_n_s * g.u_per_n_s + p.model.valve_overlap);
    EXPECT_NEAR(u, expected, 1e-3f * std::fabs(expected));
    EXPECT_LT(u, -p.model.valve_overlap);
  }
}

TEST(ProductSmc, HoldTrimNeverActsOnTheIncrementalEncodersHoldReadings) {
  const float count = 10e-6f;
  const float target = 0.1f;
  c::ProductSmc<float> law = held_law(true, count, 0.5f);
  // A reading that toggles every tick reads as 5 mm/s, which the hold brake (on by default)
  // answers; this test is about the trim.
  law.params().hold_brake_gain = 0.0f;
  for (int i = 0; i < 200; ++i) law.update(reading(target, target));
  ASSERT_TRUE(law.signals().holding);
  // The target's own count and the one below it: both hold readings, no trim.
  for (int i = 0; i < 50; ++i) {
    EXPECT_FLOAT_EQ(law.update(reading(target - count, target)), 0.0f);
    EXPECT_FLOAT_EQ(law.update(reading(target, target)), 0.0f);
  }
  EXPECT_TRUE(law.signals().holding);
}

}  // namespace
