// The end-game's lurches (smc_lurch.hpp): the breakaway pulse fired from the reading's first
// counts, and the creep scaled down with the error in counts.
#include <gtest/gtest.h>

#include <limits>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_lurch.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::reading;

constexpr float kDt = 0.002f;
constexpr float kCount = 10e-6f;  // the 0.01 mm encoder

TEST(ProductSmcLurch, FirstCountsSpeedIsTheReadingsStepTowardsTheTargetOnly) {
  c::LurchFirstCountsParams<float> p;
  p.enabled = true;
  const float e_before = 0.1e-3f;  // short of the target: towards it is +
  const float v = 0.003f;          // the filter's estimate, trailing
  // Two counts in one tick towards the target: 10 mm/s from the reading.
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, 2.0f * kCount, e_before, kCount, kDt), 0.01f);
  // The same step past the target (the error before still short): still the reading's.
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, 2.0f * kCount, 1.0f * kCount, kCount, kDt), 0.01f);
  // One count (the creep's own step), away from the target, or a filter already faster: v.
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, 1.0f * kCount, e_before, kCount, kDt), v);
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, -2.0f * kCount, e_before, kCount, kDt), v);
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, 0.02f, 2.0f * kCount, e_before, kCount, kDt), 0.02f);
  // Off, or a non-finite step: v.
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, nan, e_before, kCount, kDt), v);
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, 2.0f * kCount, nan, kCount, kDt), v);
  p.enabled = false;
  EXPECT_FLOAT_EQ(c::first_counts_speed(p, v, 2.0f * kCount, e_before, kCount, kDt), v);
}

TEST(ProductSmc, FirstCountsFireTheBreakawayPulseOnTheReadingsFirstStep) {
  // At rest 0.2 mm short after the profile, then one step of two counts towards the target:
  // the filtered estimate stays below the pulse's trigger (8 mm/s with this count), the
  // reading's step (10 mm/s) is above it.
  for (const bool on : {true, false}) {
    c::ProductSmc<float> law;
    law.params().lurch_first_counts.enabled = on;
    const float target = 0.1f;
    const float rest = target - 0.2e-3f;
    for (int i = 0; i < 100; ++i) law.update(reading(rest, target));
    ASSERT_FALSE(law.signals().breakaway_pulse);
    const float u = law.update(reading(rest + 2.0f * kCount, target));
    EXPECT_EQ(law.signals().breakaway_pulse, on);
    if (on) {
      const auto& p = law.params();
      EXPECT_FLOAT_EQ(u, -(p.breakaway_pulse.amplitude + p.overlap_scale * p.model.valve_overlap));
    }
  }
}

TEST(ProductSmcLurch, CountCreepFactorFromTheErrorInCounts) {
  c::CountCreepParams<float> p;
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, 1.0f * kCount, kCount), 1.0f);  // off
  p.enabled = true;
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, 20.0f * kCount, kCount), 1.0f);
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, -5.0f * kCount, kCount), 0.5f);
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, 0.5f * kCount, kCount), p.min_factor);
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, std::numeric_limits<float>::quiet_NaN(), kCount),
                  p.min_factor);
}

TEST(ProductSmcLurch, CountCreepFullOnceTheSlowTimeIsOver) {
  c::CountCreepParams<float> p;
  p.enabled = true;
  p.slow_time_s = 0.3f;
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, 5.0f * kCount, kCount, 0.1f), 0.5f);
  EXPECT_FLOAT_EQ(c::count_creep_factor(p, 5.0f * kCount, kCount, 0.3f), 1.0f);
  EXPECT_FLOAT_EQ(
      c::count_creep_factor(p, 5.0f * kCount, kCount, std::numeric_limits<float>::quiet_NaN()),
      1.0f);
}

TEST(ProductSmc, CountCreepBuildsTheCreepSlowerNearTheTarget) {
  // At rest 5 counts short after the profile (the reading's middle 4.5 counts off): the creep
  // grows at 0.45 of its rate with count_creep (full at 10 counts).
  float creep[2] = {0.0f, 0.0f};
  for (const bool on : {false, true}) {
    c::ProductSmc<float> law;
    law.params().count_creep.enabled = on;
    // The stuck build adds to the creep's signal; off, the signal is the creep alone.
    law.params().stuck_build.enabled = false;
    const float target = 0.1f;
    for (int i = 0; i < 50; ++i) law.update(reading(target - 5.0f * kCount, target));
    ASSERT_FALSE(law.signals().holding);
    creep[on ? 1 : 0] = law.signals().creep;
  }
  ASSERT_GT(creep[0], 0.0f);
  EXPECT_NEAR(creep[1] / creep[0], 0.45f, 0.01f);
}

TEST(ProductSmc, CountCreepAtFullStrengthAfterItsSlowTime) {
  // The same piston 0.2 s after the profile: with slow_time 0.1 s the creep grows at its full
  // rate again (its increase over the last tick as without the part).
  float step[2] = {0.0f, 0.0f};
  for (const bool on : {false, true}) {
    c::ProductSmc<float> law;
    law.params().count_creep.enabled = on;
    law.params().count_creep.slow_time_s = 0.1f;
    law.params().stuck_build.enabled = false;  // the creep's signal alone, as above
    const float target = 0.1f;
    float before = 0.0f;
    for (int i = 0; i < 100; ++i) {
      before = law.signals().creep;
      law.update(reading(target - 5.0f * kCount, target));
    }
    step[on ? 1 : 0] = law.signals().creep - before;
  }
  ASSERT_GT(step[0], 0.0f);
  EXPECT_NEAR(step[1] / step[0], 1.0f, 0.01f);
}

TEST(ProductSmcLurch, DefaultsValidFirstCountsOnCountCreepOff) {
  const c::ProductSmcParams<float> p;
  EXPECT_TRUE(c::valid(p));
  EXPECT_TRUE(p.lurch_first_counts.enabled);
  EXPECT_FALSE(p.count_creep.enabled);
  c::ProductSmcParams<float> bad = p;
  bad.lurch_first_counts.step_counts = 1.0f;  // a single count is the creep's own step
  EXPECT_FALSE(c::valid(bad));
  bad = p;
  bad.count_creep.min_factor = 0.0f;  // a piston a count off would never break away
  EXPECT_FALSE(c::valid(bad));
}

}  // namespace
