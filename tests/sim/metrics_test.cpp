// The positioning metrics on signals whose figures are known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "sim/metrics.hpp"

namespace servopneu::sim {
namespace {

Trace synthetic(double duration_s, double dt_s, double (*x_of_t)(double),
                double (*u_of_t)(double)) {
  Trace trace({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa"});
  for (double t = 0; t <= duration_s + 1e-12; t += dt_s) {
    const double x = x_of_t(t);
    trace.add_row({t, x, std::floor(x / 10e-6) * 10e-6, u_of_t(t), 5e5 - 2e5 * std::exp(-t), 3e5});
  }
  return trace;
}

constexpr double kTau = 0.05;

TEST(PositioningMetrics, FirstOrderStepHasTheAnalyticRiseAndSettlingTimes) {
  auto x = [](double t) { return t < 0.1 ? 0.0 : 0.05 * (1 - std::exp(-(t - 0.1) / kTau)); };
  auto u = [](double) { return 0.0; };
  const auto m = measure_positioning(synthetic(2.0, 1e-4, x, u), {0.1, 0.0, 0.05, 10e-6, 10e-6}, 0);
  EXPECT_NEAR(m.rise_time_s, kTau * std::log(9.0), 2e-4);
  // |target - x| = 0.05 exp(-t/tau) <= 10 um  =>  t = tau ln(5000)
  EXPECT_NEAR(m.settling_time_s, kTau * std::log(5000.0), 2e-4);
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.overshoot_mm, 0.0, 1e-12);
  EXPECT_NEAR(m.final_error_mm, 0.0, 1e-6);
}

TEST(PositioningMetrics, UnderdampedStepHasTheAnalyticOvershoot) {
  // Second order, zeta = 0.5: peak overshoot exp(-pi zeta / sqrt(1 - zeta^2)) = 16.3 %.
  auto x = [](double t) {
    const double zeta = 0.5, wn = 40.0, wd = wn * std::sqrt(1 - zeta * zeta);
    return 0.01 *
           (1 - std::exp(-zeta * wn * t) *
                    (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  };
  auto u = [](double) { return 0.0; };
  const auto m = measure_positioning(synthetic(2.0, 1e-5, x, u), {0.0, 0.0, 0.01, 10e-6, 10e-6}, 0);
  EXPECT_NEAR(m.overshoot_mm, 10.0 * std::exp(-M_PI * 0.5 / std::sqrt(0.75)), 1e-3);
}

TEST(PositioningMetrics, NegativeMovesMeasureOvershootAndExhaustOnTheOtherSide) {
  auto x = [](double t) { return 0.1 - 0.02 * std::min(t / 0.1, 1.0) - (t > 0.1 ? 0.0003 : 0.0); };
  auto u = [](double) { return 0.0; };
  const auto m = measure_positioning(synthetic(1.0, 1e-3, x, u), {0.0, 0.1, 0.08, 10e-6, 10e-6}, 0);
  EXPECT_NEAR(m.overshoot_mm, 0.3, 1e-9);
  EXPECT_FALSE(m.settled);
  EXPECT_TRUE(std::isnan(m.settling_time_s));
  // Moving to -x, chamber A exhausts: its synthetic pressure falls from 3 bar up to 5 bar.
  EXPECT_NEAR(m.min_exhaust_pressure_bar, 3.0, 1e-9);
  EXPECT_NEAR(m.final_error_mm, 0.3, 1e-9);
}

TEST(PositioningMetrics, CountsValveReversalsInTheHoldPhaseOnly) {
  auto x = [](double t) { return t < 0.5 ? 0.0 : 0.001; };
  // 50 Hz square wave in the hold phase: 100 reversals per second; ignored before it.
  auto u = [](double t) {
    if (t < 0.7) return 0.3 * std::sin(2 * M_PI * 400 * t);
    return std::sin(2 * M_PI * 50 * t) >= 0 ? 0.2 : -0.2;
  };
  const auto m =
      measure_positioning(synthetic(1.0, 1e-4, x, u), {0.5, 0.0, 0.001, 10e-6, 10e-6}, 0);
  EXPECT_NEAR(m.valve_reversals_per_s, 100.0, 8.0);
  EXPECT_NEAR(m.max_abs_u, 0.3, 1e-3);
  EXPECT_NEAR(m.hold_peak_to_peak_mm, 0.0, 1e-12);
}

TEST(PositioningMetrics, FinalErrorInCountsUsesTheMeasuredPosition) {
  auto x = [](double t) { return t < 0.1 ? 0.0 : 0.0100251; };
  auto u = [](double) { return 0.0; };
  const auto m = measure_positioning(synthetic(0.5, 1e-3, x, u), {0.1, 0.0, 0.01, 10e-6, 10e-6}, 0);
  EXPECT_DOUBLE_EQ(m.final_error_counts, -2.0);  // floor(10.0251 mm / 10 um) = 1002 counts
  EXPECT_NEAR(m.final_error_mm, -0.0251, 1e-9);
}

}  // namespace
}  // namespace servopneu::sim
