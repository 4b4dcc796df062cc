// Fuzzy PD: the rule base's symmetry and monotonicity, the inference at set centres,
// saturation, the integral, closed-loop sanity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/fuzzy_pd.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::TestPlant;
using servopneu::test::TestRandom;

namespace {

TEST(ControlFuzzy, DefaultRuleBaseIsMacVicarWhelan) {
  const auto r = c::macvicar_whelan_rules();
  EXPECT_EQ(r[3][3], 3);  // ZE, ZE -> ZE
  EXPECT_EQ(r[0][0], 0);  // NB, NB -> NB
  EXPECT_EQ(r[6][6], 6);
  EXPECT_EQ(r[6][0], 3);  // PB, NB -> ZE (on the anti-diagonal)
  EXPECT_EQ(r[5][2], 4);
  for (std::size_t i = 0; i < c::kFuzzySets; ++i)
    for (std::size_t j = 0; j < c::kFuzzySets; ++j) {
      EXPECT_EQ(r[i][j], 6 - r[6 - i][6 - j]) << i << j;  // odd symmetry
      EXPECT_EQ(r[i][j], r[j][i]);                        // e and e' weigh the same
      if (i > 0) {
        EXPECT_GE(r[i][j], r[i - 1][j]);  // monotone in e
      }
      if (j > 0) {
        EXPECT_GE(r[i][j], r[i][j - 1]);  // monotone in e'
      }
    }
}

TEST(ControlFuzzy, InferenceAtCentresGivesTheRuleOutputs) {
  c::FuzzyPdParams<double> p;
  for (std::size_t i = 0; i < c::kFuzzySets; ++i)
    for (std::size_t j = 0; j < c::kFuzzySets; ++j)
      EXPECT_NEAR(c::fuzzy_pd_surface(p, p.centers[i], p.centers[j]), p.outputs[p.rules[i][j]],
                  1e-12);
  // Halfway between two centres on e (e' at ZE): the mean of the two rule outputs.
  const double mid = 0.5 * (p.centers[4] + p.centers[5]);
  EXPECT_NEAR(c::fuzzy_pd_surface(p, mid, 0.0), 0.5 * (p.outputs[4] + p.outputs[5]), 1e-12);
}

TEST(ControlFuzzy, SurfaceIsOddSymmetricAndMonotone) {
  c::FuzzyPdParams<double> p;
  const int n = 81;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) {
      const double en = -1.2 + 2.4 * a / (n - 1);
      const double den = -1.2 + 2.4 * b / (n - 1);
      const double u = c::fuzzy_pd_surface(p, en, den);
      EXPECT_NEAR(u, -c::fuzzy_pd_surface(p, -en, -den), 1e-12);
      EXPECT_LE(std::fabs(u), 1.0 + 1e-12);  // a convex combination of the outputs
      EXPECT_GE(c::fuzzy_pd_surface(p, en + 0.01, den), u - 1e-12);
      EXPECT_GE(c::fuzzy_pd_surface(p, en, den + 0.01), u - 1e-12);
    }
  EXPECT_DOUBLE_EQ(c::fuzzy_pd_surface(p, 0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(c::fuzzy_pd_surface(p, 1.0, 1.0), 1.0);
  EXPECT_DOUBLE_EQ(c::fuzzy_pd_surface(p, -5.0, -5.0), -1.0);  // shoulders
}

TEST(ControlFuzzy, ControllerScalesInputsAndOutput) {
  c::FuzzyPdParams<double> p;
  p.ki_per_m_s = 0.0;
  p.u_scale = 0.8;
  c::FuzzyPd<double> f(p);
  ControlInput<double> in;
  in.e_m = p.e_scale_m / 3.0;  // PS on e, ZE on e'
  EXPECT_NEAR(f.update(in), 0.8 * p.outputs[4], 1e-12);
  in.e_m = p.e_scale_m;
  in.e_dot_m_s = -p.de_scale_m_s;  // PB, NB -> ZE
  EXPECT_NEAR(f.update(in), 0.0, 1e-12);
  in.e_m = 10.0;
  in.e_dot_m_s = 10.0;
  EXPECT_DOUBLE_EQ(f.update(in), 0.8);
}

TEST(ControlFuzzy, EditedRuleIsUsed) {
  c::FuzzyPdParams<double> p;
  p.ki_per_m_s = 0.0;
  p.u_scale = 1.0;
  p.rules[4][3] = 6;  // PS on e, ZE on e' -> PB
  c::FuzzyPd<double> f(p);
  ControlInput<double> in;
  in.e_m = p.e_scale_m / 3.0;
  EXPECT_NEAR(f.update(in), 1.0, 1e-12);
}

TEST(ControlFuzzy, IntegralWithClampingAntiWindup) {
  c::FuzzyPdParams<double> p;
  p.ki_per_m_s = 100.0;
  p.integral_limit = 0.3;
  p.u_scale = 1.0;
  c::FuzzyPd<double> f(p);
  ControlInput<double> in;
  in.e_m = 0.001;
  for (int k = 0; k < 100; ++k) f.update(in);
  EXPECT_NEAR(f.integral(), 100 * 0.001 * 0.002 * 100, 1e-9);
  for (int k = 0; k < 10000; ++k) f.update(in);
  EXPECT_NEAR(f.integral(), 0.3, 1e-12);
  // Outside the universe (|e| >= e_scale) the integral is held (separation).
  f.reset();
  in.e_m = p.e_scale_m;
  for (int k = 0; k < 100; ++k) f.update(in);
  EXPECT_DOUBLE_EQ(f.integral(), 0.0);
  // Saturated by the fuzzy part inside the universe: held too (clamping).
  f.reset();
  in.e_m = 0.9 * p.e_scale_m;
  in.e_dot_m_s = p.de_scale_m_s;
  for (int k = 0; k < 100; ++k) f.update(in);
  EXPECT_DOUBLE_EQ(f.integral(), 0.0);
}

TEST(ControlFuzzy, Validation) {
  c::FuzzyPdParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.rules[2][2] = 7;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.centers[3] = p.centers[2];
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.outputs[5] = 0.1f;  // below outputs[4]
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.e_scale_m = 0.0f;
  EXPECT_FALSE(c::valid(p));
}

TEST(ControlFuzzy, ReachesTargetAgainstALoad) {
  c::FuzzyPd<double> f;  // defaults
  TestPlant plant = TestPlant::dsnu25_like();
  plant.disturbance_u = -0.05;
  double peak = 0.0;
  for (int k = 0; k < 10000; ++k) {
    plant.step(f.update(plant.input<double>(0.05)));
    peak = std::max(peak, plant.y_m);
  }
  EXPECT_NEAR(plant.y_m, 0.05, 2e-5);
  EXPECT_LT(peak - 0.05, 0.0005);  // the thesis's overshoot target
}

// A bounded output alone proves nothing (valve_command() turns a NaN into 0): the
// integral must stay finite and the law must still push towards the target.
TEST(ControlFuzzy, StateStaysFiniteAndLawStillWorksAfterRandomInputs) {
  c::FuzzyPd<float> f;
  TestRandom rnd;
  for (int k = 0; k < 20000; ++k) {
    const float u = f.update(rnd.input_sometimes_non_finite<float>());
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::fabs(u), 1.0f);
    ASSERT_TRUE(std::isfinite(f.integral())) << k;
  }
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    EXPECT_GT(sign * servopneu::test::steady_response(f, sign * 0.2f), 0.1f);
  }
}

}  // namespace

namespace {

TEST(ControlFuzzy, UncheckedRuleLabelIsClamped) {
  c::FuzzyPdParams<double> p;
  p.rules[3][3] = 200;  // would index out of bounds; valid() refuses it
  EXPECT_FALSE(c::valid(p));
  EXPECT_DOUBLE_EQ(c::fuzzy_pd_surface(p, 0.0, 0.0), p.outputs[6]);
}

}  // namespace
