// Self-tuning regulator: RLS convergence on a first-order-plus-integrator plant, better
// tracking after adaptation than with the wrong prior, and the safeguards.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "firmware/control/adaptive_str.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::test::TestPlant;
using servopneu::test::TestRandom;

namespace {

// Square wave between 30 and 70 mm, 1 s half period: persistent excitation, and long
// enough for the loop (T_pos = 80 ms) to settle at the end of every half period.
constexpr int kHalfPeriod = 500;
double square_demand(int k) {
  return (k / kHalfPeriod) % 2 == 0 ? 0.07 : 0.03;
}

c::AdaptiveStrParams<double> wrong_prior() {
  c::AdaptiveStrParams<double> p;
  p.prior_gain_m_s = 0.3;  // the true plant runs at 0.75 m/s
  p.prior_tau_s = 0.08;    // true lag 30 ms
  // An exact, noise-free plant: no dead zone needed, and no integral action so that
  // the tests see the adaptation alone.
  p.adaptation_dead_zone_m_s = 0.0;
  p.integral_time_s = 0.0;
  return p;
}

struct LoopRun {
  std::vector<double> y;            // every tick
  std::vector<double> settled_err;  // mean |e| over the last 100 ticks of each half period
};

template <typename Real>
LoopRun run(c::AdaptiveStr<Real>& str, TestPlant& plant, int ticks) {
  LoopRun r;
  plant.y_m = 0.05;
  double sum = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double yd = square_demand(k);
    plant.step(static_cast<double>(str.update(plant.input<Real>(yd))));
    r.y.push_back(plant.y_m);
    if (k % kHalfPeriod >= kHalfPeriod - 100) sum += std::fabs(yd - plant.y_m);
    if (k % kHalfPeriod == kHalfPeriod - 1) {
      r.settled_err.push_back(sum / 100.0);
      sum = 0.0;
    }
  }
  return r;
}

TEST(ControlAdaptive, RlsConvergesToThePlant) {
  TestPlant plant;
  plant.disturbance_u = -0.08;  // a constant load the model must find as c
  c::AdaptiveStr<double> str(wrong_prior());
  run(str, plant, 6000);
  const auto m = str.model();
  const double a_true = std::exp(-plant.dt_s / plant.tau_s);
  EXPECT_NEAR(m.a, a_true, 2e-3);
  EXPECT_NEAR(m.gain_m_s(plant.dt_s), plant.gain_m_s, 0.02 * plant.gain_m_s);
  EXPECT_NEAR(m.tau_s(plant.dt_s), plant.tau_s, 0.05 * plant.tau_s);
  EXPECT_NEAR(m.load_u(), plant.disturbance_u, 0.01);
  EXPECT_GT(str.updates(), 0u);
}

TEST(ControlAdaptive, AdaptedLoopBehavesAsDesignedWithTheTrueModel) {
  const double load = -0.08;
  TestPlant plant_a;
  plant_a.disturbance_u = load;
  c::AdaptiveStr<double> adaptive(wrong_prior());
  const LoopRun ra = run(adaptive, plant_a, 6000);

  // The same law, no adaptation, with the wrong prior: a steady error against the load.
  TestPlant plant_f;
  plant_f.disturbance_u = load;
  auto fixed_p = wrong_prior();
  fixed_p.adapt = false;
  c::AdaptiveStr<double> fixed(fixed_p);
  const LoopRun rf = run(fixed, plant_f, 6000);

  // The same law, no adaptation, given the true model: the designed behaviour.
  TestPlant plant_t;
  plant_t.disturbance_u = load;
  c::AdaptiveStrParams<double> true_p;
  true_p.prior_gain_m_s = plant_t.gain_m_s;
  true_p.prior_tau_s = plant_t.tau_s;
  true_p.prior_load_u = load;
  true_p.adapt = false;
  true_p.integral_time_s = 0.0;
  c::AdaptiveStr<double> ideal(true_p);
  const LoopRun rt = run(ideal, plant_t, 6000);

  EXPECT_GT(rf.settled_err.back(), 2e-4);
  EXPECT_LT(ra.settled_err.back(), 0.05 * rf.settled_err.back());
  EXPECT_LT(ra.settled_err.back(), 1e-5);
  // Over the last half period the adapted loop follows the designed trajectory.
  double max_dev = 0.0;
  for (int k = 6000 - kHalfPeriod; k < 6000; ++k)
    max_dev = std::max(max_dev, std::fabs(ra.y[k] - rt.y[k]));
  EXPECT_LT(max_dev, 2e-4);  // on a 40 mm step
}

TEST(ControlAdaptive, FloatPrecisionAlsoConverges) {
  TestPlant plant;
  c::AdaptiveStrParams<float> p;
  p.prior_gain_m_s = 0.3f;
  p.prior_tau_s = 0.08f;
  p.integral_time_s = 0.0f;
  p.adaptation_dead_zone_m_s = 0.0f;
  c::AdaptiveStr<float> str(p);
  const LoopRun r = run(str, plant, 6000);
  EXPECT_NEAR(str.model().gain_m_s(0.002f), 0.75f, 0.05f);
  EXPECT_LT(r.settled_err.back(), 2e-5);
}

TEST(ControlAdaptive, IntegralActionRemovesTheBiasLeftByTheDeadZone) {
  // A dead zone stops the adaptation early and leaves c biased: a steady error that the
  // integral action removes.
  const auto settled = [](double integral_time_s) {
    TestPlant plant;
    plant.disturbance_u = -0.08;
    auto p = wrong_prior();
    p.adaptation_dead_zone_m_s = 0.002;
    p.integral_time_s = integral_time_s;
    c::AdaptiveStr<double> str(p);
    return run(str, plant, 6000).settled_err.back();
  };
  const double without = settled(0.0);
  const double with = settled(0.2);  // the default T_i
  EXPECT_GT(without, 2e-5);
  EXPECT_LT(with, 0.3 * without);
}

TEST(ControlAdaptive, DeadZoneStopsAdaptationOnSmallPredictionErrors) {
  auto p = wrong_prior();
  p.adaptation_dead_zone_m_s = 10.0;  // larger than any prediction error here
  c::AdaptiveStr<double> str(p);
  TestPlant plant;
  run(str, plant, 2000);
  EXPECT_EQ(str.updates(), 0u);
  EXPECT_NEAR(str.model().gain_m_s(0.002), 0.3, 1e-9);
}

TEST(ControlAdaptive, ProjectionKeepsTheModelWithinPhysicalBounds) {
  // Nonsense data (a random velocity signal unrelated to u) must not drive b to 0 or
  // below, nor a outside its bounds.
  c::AdaptiveStrParams<double> p;
  c::AdaptiveStr<double> str(p);
  TestRandom rnd;
  for (int k = 0; k < 20000; ++k) {
    servopneu::fw::ControlInput<double> in;
    in.v_m_s = rnd.symmetric(2.0);
    in.e_m = rnd.symmetric(0.05);
    const double u = str.update(in);
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::fabs(u), 1.0);
    const auto m = str.model();
    ASSERT_GE(m.b, (1.0 - std::exp(-0.002 / p.tau_max_s)) * p.gain_min_m_s * (1 - 1e-12));
    ASSERT_LE(m.a, std::exp(-0.002 / p.tau_max_s) + 1e-12);
    ASSERT_GE(m.a, std::exp(-0.002 / p.tau_min_s) - 1e-12);
    ASSERT_LE(std::fabs(m.c),
              p.load_max_u * (1 - std::exp(-0.002 / p.tau_min_s)) * p.gain_max_m_s + 1e-12);
    ASSERT_LE(str.covariance_trace(), p.covariance_trace_max * (1 + 1e-9));
  }
}

TEST(ControlAdaptive, CovarianceTraceBoundedWithoutExcitation) {
  // At rest on target nothing excites the model; forgetting alone would blow P up.
  auto p = wrong_prior();
  p.adaptation_dead_zone_m_s = 0.0;
  p.forgetting = 0.95;
  c::AdaptiveStr<double> str(p);
  servopneu::fw::ControlInput<double> in;
  for (int k = 0; k < 5000; ++k) str.update(in);
  EXPECT_LE(str.covariance_trace(), p.covariance_trace_max * (1 + 1e-9));
  EXPECT_GT(str.covariance_trace(), 0.0);
}

TEST(ControlAdaptive, ResetReturnsToPriorRestartKeepsModel) {
  c::AdaptiveStr<double> str(wrong_prior());
  TestPlant plant;
  run(str, plant, 3000);
  const double learned = str.model().gain_m_s(0.002);
  EXPECT_GT(learned, 0.5);
  str.restart();
  servopneu::fw::ControlInput<double> in;
  str.update(in);
  EXPECT_DOUBLE_EQ(str.model().gain_m_s(0.002), learned);
  str.reset();
  str.update(in);
  EXPECT_NEAR(str.model().gain_m_s(0.002), 0.3, 1e-9);
}

TEST(ControlAdaptive, Validation) {
  c::AdaptiveStrParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.forgetting = 1.01f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.prior_gain_m_s = 10.0f;  // outside [gain_min, gain_max]
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.velocity_time_constant_s = 0.2f;  // slower than the position loop
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.gain_min_m_s = 0.0f;
  EXPECT_FALSE(c::valid(p));
}

// A bounded output alone proves nothing (valve_command() turns a NaN into 0): the
// estimates, the covariance and the integral must stay finite, and the law must still
// push towards the target afterwards.
TEST(ControlAdaptive, StateStaysFiniteAndLawStillWorksAfterRandomInputs) {
  c::AdaptiveStr<float> str;
  TestRandom rnd;
  for (int k = 0; k < 20000; ++k) {
    const float u = str.update(rnd.input_sometimes_non_finite<float>());
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::fabs(u), 1.0f);
    const auto m = str.model();
    ASSERT_TRUE(std::isfinite(m.a) && std::isfinite(m.b) && std::isfinite(m.c)) << k;
    for (const auto& row : str.covariance()) ASSERT_TRUE(servopneu::test::all_finite(row)) << k;
    ASSERT_TRUE(std::isfinite(str.integral_m_s())) << k;
  }
  EXPECT_GT(str.updates(), 0u);  // the random stretch did exercise the estimator
  // Not stuck at the closed centre. The sign is not asserted: the piston held still tells
  // the estimator nothing, and a large load estimate left by the random stretch may call
  // for braking first.
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    EXPECT_GT(std::fabs(servopneu::test::steady_response(str, sign * 0.2f)), 0.3f);
  }
}

}  // namespace
