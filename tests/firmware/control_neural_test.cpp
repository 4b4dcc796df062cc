// RBF neural compensation: learning reduces the tracking error on a plant with a load
// and a dead band (friction), bounded weights, and the same law without learning as
// the baseline.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "firmware/control/rbf_compensator.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::test::TestPlant;
using servopneu::test::TestRandom;

namespace {

constexpr double kPeriodS = 2.0;
constexpr int kTicksPerPeriod = 1000;

// RMS tracking error of each period of a 0.5 Hz sine, 40 mm amplitude, around 100 mm.
template <typename Real>
std::vector<double> track(c::RbfCompensator<Real>& law, int periods) {
  TestPlant plant = TestPlant::dsnu25_like();
  plant.y_m = 0.1;
  plant.dead_band = 0.04;       // valve overlap + static friction
  plant.disturbance_u = -0.06;  // a constant load
  std::vector<double> rms;
  double sum = 0.0;
  for (int k = 0; k < periods * kTicksPerPeriod; ++k) {
    const double t = k * plant.dt_s;
    const double w = 2.0 * std::numbers::pi / kPeriodS;
    const double yd = 0.1 + 0.04 * std::sin(w * t);
    const double yd_dot = 0.04 * w * std::cos(w * t);
    const double yd_ddot = -0.04 * w * w * std::sin(w * t);
    plant.step(static_cast<double>(law.update(plant.input<Real>(yd, yd_dot, yd_ddot))));
    sum += (yd - plant.y_m) * (yd - plant.y_m);
    if ((k + 1) % kTicksPerPeriod == 0) {
      rms.push_back(std::sqrt(sum / kTicksPerPeriod));
      sum = 0.0;
    }
  }
  return rms;
}

TEST(ControlNeural, LearningReducesTrackingError) {
  c::RbfCompensator<double> learning;  // defaults
  const auto rms = track(learning, 15);
  c::RbfParams<double> fixed_p;
  fixed_p.learn = false;
  c::RbfCompensator<double> fixed(fixed_p);
  const auto rms_fixed = track(fixed, 15);
  // Without learning it is a plain PD + feed-forward: the error stays where it is.
  EXPECT_NEAR(rms_fixed.back(), rms_fixed[1], 0.05 * rms_fixed[1]);
  // With learning the error is a fraction of the PD's, from the first period on.
  EXPECT_LT(rms.front(), 0.5 * rms_fixed.front());
  EXPECT_LT(rms.back(), 0.2 * rms_fixed.back());
  EXPECT_LE(rms.back(), rms.front());
}

TEST(ControlNeural, SlowLearningImprovesPeriodAfterPeriod) {
  c::RbfParams<double> p;
  p.learning_rate = 2.0;  // a tenth of the default, to watch the learning happen
  c::RbfCompensator<double> law(p);
  const auto rms = track(law, 15);
  EXPECT_LT(rms[3], 0.6 * rms[0]);
  EXPECT_LT(rms.back(), 0.5 * rms.front());
}

TEST(ControlNeural, FloatPrecisionAlsoLearns) {
  c::RbfCompensator<float> learning;
  c::RbfParams<float> fixed_p;
  fixed_p.learn = false;
  c::RbfCompensator<float> fixed(fixed_p);
  EXPECT_LT(track(learning, 15).back(), 0.2 * track(fixed, 15).back());
}

TEST(ControlNeural, WeightsStayBoundedAndResetForgets) {
  c::RbfParams<double> p;
  p.learning_rate = 1e5;  // absurdly fast: the projection must hold
  p.e_modification = 0.0;
  c::RbfCompensator<double> law(p);
  TestRandom rnd;
  for (int k = 0; k < 20000; ++k) {
    const double u = law.update(rnd.input_sometimes_non_finite<double>());
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::fabs(u), 1.0);
    for (double w : law.weights()) ASSERT_LE(std::fabs(w), p.weight_max);  // false for NaN
    ASSERT_TRUE(std::isfinite(law.last_network_output())) << k;
  }
  // valve_command() would hide a poisoned network as 0: the law still pushes to the target.
  for (const double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    EXPECT_GT(sign * servopneu::test::steady_response(law, sign * 0.2), 0.3);
  }
  law.restart();
  double norm = 0.0;
  for (double w : law.weights()) norm += std::fabs(w);
  EXPECT_GT(norm, 0.0);  // restart keeps what was learned
  law.reset();
  for (double w : law.weights()) EXPECT_EQ(w, 0.0);
}

TEST(ControlNeural, DeadZoneStopsLearning) {
  c::RbfParams<double> p;
  p.learning_dead_zone_m_s = 100.0;
  c::RbfCompensator<double> law(p);
  track(law, 2);
  for (double w : law.weights()) EXPECT_EQ(w, 0.0);
}

TEST(ControlNeural, EModificationShrinksTheWeights) {
  // e-modification trades a little accuracy for weights that cannot drift: the larger
  // sigma, the smaller the weights the same task ends with.
  const auto max_weight = [](double sigma) {
    c::RbfParams<double> p;
    p.e_modification = sigma;
    c::RbfCompensator<double> law(p);
    track(law, 5);
    double m = 0.0;
    for (double w : law.weights()) m = std::max(m, std::fabs(w));
    return m;
  };
  const double none = max_weight(0.0);
  const double strong = max_weight(20.0);
  EXPECT_GT(none, 0.0);
  EXPECT_LT(strong, 0.7 * none);
}

TEST(ControlNeural, Validation) {
  c::RbfParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.y_max_m = p.y_min_m;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.weight_max = 2.0f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.lambda_per_s = 0.0f;
  EXPECT_FALSE(c::valid(p));
}

}  // namespace
