// The product law's per-direction flow gain from the chamber pressures (smc_flow_gain.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_flow_gain.hpp"
#include "tests/firmware/axis_model_fixtures.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

// The dsnu25 at 4 bar gauge held at 30 mm against a 2 kN/m spring relaxed at 100 mm (140 N
// towards +x): the chamber pressures the twin settles at (docs/product-law-log.md, "Spring loads").
c::PneumaticAxisModel<float> four_bar() {
  return servopneu::test::dsnu25_at_four_bar();
}
constexpr float kSpringPa = 1.31e5f;
constexpr float kSpringPb = 4.73e5f;

TEST(ProductSmcFlowGain, AtTheMeanPressureTheTwoDirectionsAverageToTheNominalGain) {
  const auto m = four_bar();
  const float mean = (m.supply_pa + m.atmospheric_pa) / 2.0f;
  for (float y : {0.02f, 0.1f, 0.18f}) {
    const auto g = c::directional_speed_gain(m, y, mean, mean);
    const float nominal = c::operating_point(m, y).velocity_gain_m_s;
    EXPECT_NEAR((g.plus_m_s + g.minus_m_s) / 2.0f, nominal, 1e-3f * nominal) << y;
  }
}

TEST(ProductSmcFlowGain, ASpringLoadMakesTheAssistedDirectionFastAndTheOpposedOneSlow) {
  const auto m = four_bar();
  const float y = 0.03f;
  const float nominal = c::operating_point(m, y).velocity_gain_m_s;
  const auto g = c::directional_speed_gain(m, y, kSpringPa, kSpringPb);
  // +x fills A from near atmosphere and exhausts B from near supply: both choked.
  EXPECT_GT(g.plus_m_s, 1.5f * nominal);
  // -x fills B within 0.3 bar of supply and exhausts A from 1.3 bar.
  EXPECT_LT(g.minus_m_s, 0.5f * nominal);

  c::FlowGainParams<float> p;
  p.enabled = true;
  p.max_ratio = 100.0f;
  const float up = c::flow_gain_scale(p, m, y, true, kSpringPa, kSpringPb, 0.1f);
  const float down = c::flow_gain_scale(p, m, y, true, kSpringPa, kSpringPb, -0.1f);
  EXPECT_NEAR(up, nominal / g.plus_m_s, 1e-4f);
  EXPECT_NEAR(down, nominal / g.minus_m_s, 1e-3f * down);
  // Bounded either way.
  p.max_ratio = 1.5f;
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, y, true, kSpringPa, kSpringPb, 0.1f), 1.0f / 1.5f);
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, y, true, kSpringPa, kSpringPb, -0.1f), 1.5f);
}

TEST(ProductSmcFlowGain, OneWhenOffWithoutPressuresOrWithoutACommand) {
  const auto m = four_bar();
  c::FlowGainParams<float> p;
  EXPECT_TRUE(p.enabled);  // on by default: it acts only where the pressures are read
  p.enabled = false;
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, 0.03f, true, kSpringPa, kSpringPb, 0.1f), 1.0f);
  p.enabled = true;
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, 0.03f, false, kSpringPa, kSpringPb, 0.1f), 1.0f);
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, 0.03f, true, kSpringPa, kSpringPb, 0.0f), 1.0f);
  EXPECT_FLOAT_EQ(c::flow_gain_scale(p, m, 0.03f, true, NAN, kSpringPb, 0.1f), 1.0f);
  // A chamber read at supply (its filling port closed) asks for the bound, not infinity.
  const float s = c::flow_gain_scale(p, m, 0.03f, true, m.supply_pa, m.supply_pa, -0.1f);
  EXPECT_TRUE(std::isfinite(s));
  EXPECT_LE(s, p.max_ratio);
  c::FlowGainParams<float> bad;
  bad.max_ratio = 0.5f;
  EXPECT_FALSE(c::valid(bad));
}

// The law's command, beyond the overlap compensation, is the one without the part times the
// direction's scale.
TEST(ProductSmc, FlowGainScalesTheCommandByItsDirectionAtTheMeasuredPressures) {
  for (float target : {0.035f, 0.025f}) {
    auto run = [&](bool enabled) {
      c::ProductSmc<float> law;
      law.params().model = four_bar();
      law.params().fine.enabled = false;
      law.params().flow_gain.enabled = enabled;
      law.params().flow_gain.max_ratio = 4.0f;
      ControlInput<float> in;
      in.y_m = 0.03f;
      in.y_d_m = target;
      in.e_m = target - in.y_m;
      in.has_pressures = true;
      in.pa_pa = kSpringPa;
      in.pb_pa = kSpringPb;
      const float u = law.update(in);
      return std::make_pair(u, law.signals().flow_scale);
    };
    const auto [u_off, scale_off] = run(false);
    const auto [u_on, scale] = run(true);
    EXPECT_FLOAT_EQ(scale_off, 1.0f);
    const float dir = target > 0.03f ? 1.0f : -1.0f;
    servopneu::test::expect_scaled_beyond_overlap(u_off, u_on, scale, dir, target);
    if (dir > 0)
      EXPECT_LT(scale, 0.7f);  // assisted by the spring: less command
    else
      EXPECT_GT(scale, 2.0f);  // against the spring: more command
  }
}

}  // namespace

namespace {

TEST(ProductSmcFlowGain, PressuresArePrimedThenLowPassed) {
  c::FlowGainParams<float> p;
  p.filter_s = 0.2f;
  c::FlowGainPressures<float> f;
  EXPECT_FALSE(f.valid());
  f.update(p, true, 2e5f, 4e5f, 0.002f);
  ASSERT_TRUE(f.valid());
  EXPECT_FLOAT_EQ(f.pa_pa(), 2e5f);
  EXPECT_FLOAT_EQ(f.pb_pa(), 4e5f);
  // A step of 1 bar in A: after one time constant about 63 % of it.
  for (int i = 0; i < 100; ++i) f.update(p, true, 3e5f, 4e5f, 0.002f);
  EXPECT_NEAR(f.pa_pa(), 2e5f + 0.632f * 1e5f, 0.01e5f);
  EXPECT_FLOAT_EQ(f.pb_pa(), 4e5f);
  // Without a reading the estimate is dropped and the next reading primes it again.
  f.update(p, false, 0.0f, 0.0f, 0.002f);
  EXPECT_FALSE(f.valid());
  f.update(p, true, 1.5e5f, 4.5e5f, 0.002f);
  EXPECT_FLOAT_EQ(f.pa_pa(), 1.5e5f);
}

// The law takes the scale from the filtered pressures: a swing of the readings for one tick
// (a move at the air-spring frequency) leaves it almost where the held load put it.
TEST(ProductSmc, FlowGainFollowsTheFilteredPressuresNotOneTicksSwing) {
  c::ProductSmc<float> law;
  law.params().model = four_bar();
  law.params().fine.enabled = false;
  law.params().flow_gain.enabled = true;
  ControlInput<float> in;
  in.y_m = 0.03f;
  in.y_d_m = 0.025f;
  in.e_m = in.y_d_m - in.y_m;
  in.has_pressures = true;
  in.pa_pa = kSpringPa;
  in.pb_pa = kSpringPb;
  law.update(in);
  const float held = law.signals().flow_scale;
  EXPECT_GT(held, 2.0f);
  in.pa_pa = kSpringPb;  // the chambers swapped for one tick
  in.pb_pa = kSpringPa;
  law.update(in);
  EXPECT_NEAR(law.signals().flow_scale, held, 0.1f * held);
}

}  // namespace
