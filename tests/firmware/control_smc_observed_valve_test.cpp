// The valve's flow gain observed from the profile's travel against its net command
// (smc_observed_valve.hpp).
#include <gtest/gtest.h>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/smc_observed_valve.hpp"

namespace {

namespace c = servopneu::fw::control;

constexpr float kDt = 0.002f;
constexpr float kKv = 0.1f;  // nominal speed per unit command, m/s
constexpr float kOverlap = 0.015f;

// A profile of `ticks` ticks on a valve `gain` times the nominal: command u, the piston's
// speed that gain's (the command of lag_ticks before: the same u), then the profile ends.
void profile(c::ObservedValve<float>& o, const c::ObservedValveParams<float>& p, float u,
             float gain, int ticks) {
  const float v = gain * kKv * (u - kOverlap);
  for (int i = 0; i < ticks; ++i) o.update(p, true, v, kKv, kOverlap, u, kDt);
  o.update(p, false, 0.0f, kKv, kOverlap, 0.0f, kDt);
}

c::ObservedValveParams<float> on(float min_ratio) {
  c::ObservedValveParams<float> p;
  p.enabled = true;
  p.min_ratio = min_ratio;
  return p;
}

TEST(ProductSmcObservedValve, ALargerValveRaisesTheModelsConductanceAfterTheProfile) {
  const auto p = on(1.5f);
  c::ObservedValve<float> o;
  o.reset();
  // 0.1 * 0.1 m/s * 0.2 s = 2 mm predicted, 4 mm travelled: twice the valve.
  profile(o, p, 0.115f, 2.0f, 100);
  EXPECT_NEAR(o.ratio(p), 2.0f, 0.05f);
  const c::PneumaticAxisModel<float> told{};
  EXPECT_NEAR(o.model(p, told).valve_conductance_m3_per_s_pa,
              2.0f * told.valve_conductance_m3_per_s_pa,
              0.05f * told.valve_conductance_m3_per_s_pa);
}

TEST(ProductSmcObservedValve, TheToldValveAndASlowerOneKeepTheModel) {
  const auto p = on(1.5f);
  c::ObservedValve<float> o;
  o.reset();
  profile(o, p, 0.115f, 1.0f, 100);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
  profile(o, p, 0.115f, 0.5f, 100);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
}

TEST(ProductSmcObservedValve, BoundedToMaxRatioAndCancellingCommandsPredictNothing) {
  auto p = on(3.0f);
  c::ObservedValve<float> o;
  o.reset();
  // Commands that cancel (a braked lurch) with the piston travelling 2 mm forward.
  for (int i = 0; i < 100; ++i) {
    const float u = i % 2 == 0 ? 0.115f : -0.115f;
    o.update(p, true, 0.01f, kKv, kOverlap, u, kDt);
  }
  o.update(p, false, 0.0f, kKv, kOverlap, 0.0f, kDt);
  EXPECT_FLOAT_EQ(o.ratio(p), p.max_ratio);
}

TEST(ProductSmcObservedValve, OnlyAfterTheProfileAndOffByDefault) {
  auto p = on(1.5f);
  p.after_profile = true;
  c::ObservedValve<float> o;
  o.reset();
  const float v = 2.0f * kKv * 0.1f;
  for (int i = 0; i < 100; ++i) o.update(p, true, v, kKv, kOverlap, 0.115f, kDt);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);  // still in the profile
  p.after_profile = false;
  EXPECT_NEAR(o.ratio(p), 2.0f, 0.05f);
  EXPECT_FALSE(c::ObservedValveParams<float>{}.enabled);
  EXPECT_FLOAT_EQ(o.ratio(c::ObservedValveParams<float>{}), 1.0f);
  o.reset();
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
  EXPECT_TRUE(c::valid(c::ObservedValveParams<float>{}));
  c::ObservedValveParams<float> bad;
  bad.min_ratio = 0.5f;
  EXPECT_FALSE(c::valid(bad));
}

TEST(ProductSmcObservedValve, ASlowerValveCountsOnlyBelowSlowRatioAndAfterSlowMinTravel) {
  auto p = on(8.0f);
  p.slow_ratio = 0.7f;
  p.slow_min_travel_m = 0.005f;
  c::ObservedValve<float> o;
  o.reset();
  // Half the valve: 0.5 * 0.1 m/s/unit * 0.1 = 5 mm/s; 0.2 s = 1 mm, short of 5 mm.
  profile(o, p, 0.115f, 0.5f, 100);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
  // 1.2 s = 6 mm: the slower valve counts, R = 0.5 (above the bound 0.5: kept).
  p.slow_bound = 0.4f;
  profile(o, p, 0.115f, 0.5f, 600);
  EXPECT_NEAR(o.ratio(p), 0.5f, 0.02f);
  const c::PneumaticAxisModel<float> told{};
  EXPECT_NEAR(o.model(p, told).valve_conductance_m3_per_s_pa,
              0.5f * told.valve_conductance_m3_per_s_pa,
              0.02f * told.valve_conductance_m3_per_s_pa);
  // Bounded below by slow_bound.
  p.slow_bound = 0.6f;
  profile(o, p, 0.115f, 0.5f, 600);
  EXPECT_FLOAT_EQ(o.ratio(p), 0.6f);
  // A ratio between slow_ratio and min_ratio is the valve as told.
  profile(o, p, 0.115f, 0.8f, 600);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
  // Off (slow_ratio 0, the default): the slower valve is the told one.
  p.slow_ratio = 0.0f;
  profile(o, p, 0.115f, 0.5f, 600);
  EXPECT_FLOAT_EQ(o.ratio(p), 1.0f);
  EXPECT_FLOAT_EQ(c::ObservedValveParams<float>{}.slow_ratio, 0.0f);
}

TEST(ProductSmcObservedValve, SlowBoundedLowersTheBandwidthByTheSlowRatioOnly) {
  auto p = on(1.5f);
  p.slow_ratio = 0.7f;
  p.slow_min_travel_m = 0.001f;
  c::ObservedValve<float> o;
  o.reset();
  profile(o, p, 0.115f, 0.5f, 600);
  EXPECT_FLOAT_EQ(o.bandwidth_factor(p), 1.0f);  // slow_bounded off
  p.slow_bounded = true;
  EXPECT_NEAR(o.bandwidth_factor(p), 0.5f, 0.02f);
  // A larger valve keeps the bound (bounded_reaching_gain() lowers it by the conductance).
  profile(o, p, 0.115f, 2.0f, 600);
  EXPECT_NEAR(o.ratio(p), 2.0f, 0.05f);
  EXPECT_FLOAT_EQ(o.bandwidth_factor(p), 1.0f);
  EXPECT_FALSE(c::ObservedValveParams<float>{}.slow_bounded);
  c::ObservedValveParams<float> bad;
  bad.slow_ratio = 1.5f;
  EXPECT_FALSE(c::valid(bad));
  bad = {};
  bad.slow_bound = 0.0f;
  EXPECT_FALSE(c::valid(bad));
}

}  // namespace
