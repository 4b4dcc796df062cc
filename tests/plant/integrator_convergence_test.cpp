// The fast fixed-step integrator against the adaptive reference on the standard open-loop
// scenario (dsnu25, valve pulses both ways for 2 s, LuGre friction with stick phases).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

double sine_volts(double t_s) {
  return 5.0 + 0.6 * std::sin(2.0 * std::numbers::pi * 2.0 * t_s);
}

// long_steps false: the fixed steps alone, whose order the step sequence below measures
// (the long steps' tolerance would put a floor under it).
std::vector<double> trajectory(IntegratorMode mode, double fast_step_s, double tolerance,
                               double (*volts)(double) = test::standard_pulse_volts,
                               bool long_steps = true) {
  AxisParams p = test::preset("dsnu25");
  p.integrator.mode = mode;
  p.integrator.long_steps = long_steps;
  if (fast_step_s > 0.0) p.integrator.fast_step_s = fast_step_s;
  if (tolerance > 0.0) p.integrator.reference_tolerance = tolerance;
  AxisModel model(p);
  model.reset_at_rest(0.1);
  std::vector<double> x;
  test::run_open_loop(model, 2.0, volts, [&](const AxisModel& m) { x.push_back(m.state().x_m); });
  return x;
}

double max_error_m(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i)
    e = std::max(e, std::abs(a[i] - b[i]));
  return e;
}

TEST(IntegratorConvergence, FastModeConvergesToTheReference) {
  const std::vector<double> truth = trajectory(IntegratorMode::reference, 0.0, 1e-11);
  // The scenario really moves (several cm) and the reference agrees with itself.
  EXPECT_GT(
      *std::max_element(truth.begin(), truth.end()) - *std::min_element(truth.begin(), truth.end()),
      0.05);
  const double self = max_error_m(trajectory(IntegratorMode::reference, 0.0, 1e-9), truth);
  EXPECT_LT(self, 1e-7);

  const double steps_s[] = {200e-6, 100e-6, 50e-6, 25e-6};
  double errors[4];
  for (int i = 0; i < 4; ++i) {
    errors[i] = max_error_m(
        trajectory(IntegratorMode::fast, steps_s[i], 0.0, test::standard_pulse_volts, false),
        truth);
    RecordProperty("max_error_nm_at_" + std::to_string(static_cast<int>(steps_s[i] * 1e6)) + "us",
                   static_cast<int>(errors[i] * 1e9));
  }
  // Below 1 um at the default step, and shrinking with the step (at least first order
  // across each halving pair; LuGre's |v| and the stop contact are not smooth).
  const double default_step = AxisParams{}.integrator.fast_step_s;
  EXPECT_LT(max_error_m(trajectory(IntegratorMode::fast, default_step, 0.0), truth), 1e-6);
  EXPECT_LT(errors[0], 1e-6);
  EXPECT_LT(errors[1], 0.5 * errors[0]);
  EXPECT_LT(errors[2], 0.5 * errors[1]);
  EXPECT_LT(errors[3], 0.5 * errors[2]);
}

TEST(IntegratorConvergence, RepeatedStopImpactsStayBelowOneMicron) {
  // A 2 Hz valve sine drives the piston into the rod-end stop twice a second: the impacts
  // (0.4 ms contact) are where a fixed step loses accuracy unless it resolves them.
  const std::vector<double> truth = trajectory(IntegratorMode::reference, 0.0, 1e-11, sine_volts);
  EXPECT_GT(*std::max_element(truth.begin(), truth.end()), AxisParams{}.cylinder.stroke_m);
  const double error = max_error_m(
      trajectory(IntegratorMode::fast, AxisParams{}.integrator.fast_step_s, 0.0, sine_volts),
      truth);
  RecordProperty("max_error_nm_impacts", static_cast<int>(error * 1e9));
  EXPECT_LT(error, 1e-6);
}

// The long steps (IntegratorParams::long_steps, scenario key integrator.long_steps) against the
// reference on the benchmark scenarios of bench/plant_twin_throughput_bench.cpp: below 1 um, and
// really taken (a broken estimate that refused every try would leave only the fixed steps).
TEST(IntegratorConvergence, LongStepsStayBelowOneMicronOfTheReference) {
  const auto check = [](double (*volts)(double), double payload_kg, double duration_s,
                        long min_long_segments) {
    const auto run = [&](IntegratorMode mode, double tolerance, long* long_segments) {
      AxisParams p = test::preset("dsnu25");
      p.load.payload_kg = payload_kg;
      p.integrator.mode = mode;
      p.integrator.long_steps = true;
      if (tolerance > 0.0) p.integrator.reference_tolerance = tolerance;
      AxisModel model(p);
      model.reset_at_rest(0.1);
      std::vector<double> x;
      test::run_open_loop(model, duration_s, volts,
                          [&](const AxisModel& m) { x.push_back(m.state().x_m); });
      if (long_segments != nullptr) *long_segments = model.long_steps_taken();
      return x;
    };
    const std::vector<double> truth = run(IntegratorMode::reference, 1e-11, nullptr);
    long long_segments = 0;
    const std::vector<double> fast = run(IntegratorMode::fast, 0.0, &long_segments);
    EXPECT_EQ(fast.size(), truth.size());
    EXPECT_LT(max_error_m(fast, truth), 1e-6);
    EXPECT_GE(long_segments, min_long_segments);
  };
  // 2 ms ticks: 1000 in 2 s, 5000 in 10 s.
  check(test::standard_pulse_volts, 0.0, 2.0, 500);
  check(sine_volts, 0.0, 2.0, 300);
  check([](double t_s) { return t_s >= 0.1 && t_s < 0.11 ? 5.6 : 5.0; }, 1.0, 10.0, 4500);
}

}  // namespace
}  // namespace servopneu::plant
