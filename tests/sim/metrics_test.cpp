// The positioning metrics on signals whose figures are known in closed form.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <string>
#include <vector>

#include "sim/metrics.hpp"
#include "sim/sweep.hpp"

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

// Every figure of docs/metrics.md pinned on a hand-made trace of 17 samples, 0.125 s apart,
// so that an off-by-one sample in any definition moves it by a whole period.
TEST(PositioningMetrics, EveryFigureOnAHandMadeTrace) {
  struct Row {
    double x_m, x_meas_m, u, pa_pa, pb_pa;
  };
  const Row rows[] = {
      {0.0, 0.0, 0.0, 3e5, 3e5},            // 0.000
      {0.0, 0.0, -0.95, 3e5, 1.0e5},        // 0.125  before the start: u counts, pb not
      {0.0, 0.0, 0.5, 3e5, 3e5},            // 0.250  start
      {0.005, 0.005, 0.5, 3e5, 3e5},        // 0.375  5 %
      {0.02, 0.02, 0.5, 3e5, 3e5},          // 0.500  20 %: first past 10 %
      {0.08, 0.08, -0.9, 1.1e5, 3e5},       // 0.625  pa low, but A is not exhausting
      {0.095, 0.095, -0.5, 3e5, 3e5},       // 0.750  95 %: first past 90 %
      {0.104, 0.104, -0.5, 3e5, 3e5},       // 0.875  peak, 4 mm past
      {0.1015, 0.1015, 0.1, 3e5, 1.5e5},    // 1.000  outside the 1 mm band
      {0.0995, 0.0995, 0.1, 3e5, 3e5},      // 1.125  inside
      {0.0985, 0.0985, 0.1, 3e5, 3e5},      // 1.250  outside: the last time
      {0.0992, 0.0992, -0.3, 3e5, 1.45e5},  // 1.375  settled from here (move ends here)
      {0.1002, 0.1002, 0.2, 3e5, 1.2e5},    // 1.500  hold phase from here
      {0.1008, 0.1008, -0.1, 3e5, 3e5},     // 1.625  reversal 1
      {0.0997, 0.0997, 0.003, 3e5, 3e5},    // 1.750  within the centre dead band
      {0.1003, 0.1003, 0.1, 3e5, 3e5},      // 1.875  reversal 2
      {0.1001, 0.1003, -0.004, 3e5, 3e5},   // 2.000  dead band; measured 3 counts short
  };
  Trace trace({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa"});
  for (std::size_t k = 0; k < std::size(rows); ++k) {
    const Row& r = rows[k];
    trace.add_row({0.125 * static_cast<double>(k), r.x_m, r.x_meas_m, r.u, r.pa_pa, r.pb_pa});
  }
  const MoveWindow move{0.25, 0.0, 0.1, 0.001, 1e-4};
  const auto m = measure_positioning(trace, move, 2.5);
  constexpr double kExact = 1e-12;
  EXPECT_NEAR(m.final_error_mm, -0.1, kExact);     // true position
  EXPECT_EQ(m.final_error_counts, -3.0);           // measured position
  EXPECT_NEAR(m.overshoot_mm, 4.0, kExact);        // 104 mm
  EXPECT_NEAR(m.rise_time_s, 0.75 - 0.5, kExact);  // 20 % sample to 95 % sample
  EXPECT_TRUE(m.settled);
  EXPECT_NEAR(m.settling_time_s, 1.375 - 0.25, kExact);  // first sample of the good stay
  // Hold phase: the last 30 % of the 1.75 s after the start begins at 1.475 s, so its
  // first sample is the one at 1.5 s: x from 99.7 to 100.8 mm, 2 reversals in 0.5 s.
  EXPECT_EQ(m.hold_start_s, 1.5);
  EXPECT_NEAR(m.hold_peak_to_peak_mm, 1.1, kExact);
  EXPECT_NEAR(m.valve_reversals_per_s, 4.0, kExact);
  // Chamber B from the start to the settling sample, both included.
  EXPECT_NEAR(m.min_exhaust_pressure_bar, 1.45, kExact);
  EXPECT_EQ(m.air_consumption_nl, 2.5);
  EXPECT_EQ(m.max_abs_u, 0.95);  // the whole run, before the start too
  const auto json = m.to_json();
  EXPECT_NEAR(json.at("settling_time_s").get<double>(), 1.125, kExact);
  EXPECT_EQ(json.at("settled").get<bool>(), true);

  // Never outside the band after the start: settled at once.
  Trace still({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa"});
  for (int k = 0; k < 5; ++k) still.add_row({0.125 * k, 0.1, 0.1, 0.0, 3e5, 3e5});
  const auto s = measure_positioning(still, move, 0.0);
  EXPECT_TRUE(s.settled);
  EXPECT_EQ(s.settling_time_s, 0.0);
  EXPECT_NEAR(s.overshoot_mm, 0.0, kExact);
}

// The settling time after the profile's end on a hand-made trace, 0.125 s apart: the
// demand moves (speed, then only acceleration) until 0.625 s, so the profile ends at the
// sample of 0.75 s; the piston stays in the 1 mm band from 1.125 s on.
TEST(PositioningMetrics, SettledAfterTheProfileCountsFromTheFirstSampleAtRest) {
  struct Row {
    double x_m, v_d, a_d;
  };
  const Row rows[] = {
      {0.0, 0.0, 0.0},     // 0.000
      {0.0, 0.0, 1.0},     // 0.125  before the start: not the profile's end
      {0.0, 0.1, 1.0},     // 0.250  start
      {0.02, 0.3, 0.0},    // 0.375
      {0.06, 0.3, -1.0},   // 0.500
      {0.09, 0.0, -1.0},   // 0.625  speed 0, still decelerating
      {0.0985, 0.0, 0.0},  // 0.750  the profile's end
      {0.1015, 0.0, 0.0},  // 0.875
      {0.1008, 0.0, 0.0},  // 1.000  inside
      {0.0985, 0.0, 0.0},  // 1.125  outside: the last time
      {0.0995, 0.0, 0.0},  // 1.250  settled from here
      {0.1001, 0.0, 0.0},  // 1.375
  };
  Trace trace({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa", "y_d_dot_m_s", "y_d_ddot_m_s2"});
  for (std::size_t k = 0; k < std::size(rows); ++k) {
    const Row& r = rows[k];
    trace.add_row({0.125 * static_cast<double>(k), r.x_m, r.x_m, 0.0, 3e5, 3e5, r.v_d, r.a_d});
  }
  const MoveWindow move{0.25, 0.0, 0.1, 0.001, 1e-4};
  constexpr double kExact = 1e-12;
  const auto m = measure_positioning(trace, move, 0.0);
  EXPECT_NEAR(m.profile_end_s, 0.75, kExact);
  EXPECT_NEAR(m.settling_time_s, 1.25 - 0.25, kExact);
  EXPECT_NEAR(m.settled_after_profile_s, 1.25 - 0.75, kExact);
  EXPECT_NEAR(m.to_json().at("settled_after_profile_s").get<double>(), 0.5, kExact);

  // With the demand's speed only (the unit's trace), the profile ends where the speed does.
  Trace speed_only({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa", "y_d_dot_m_s"});
  for (std::size_t k = 0; k < std::size(rows); ++k)
    speed_only.add_row(
        {0.125 * static_cast<double>(k), rows[k].x_m, rows[k].x_m, 0.0, 3e5, 3e5, rows[k].v_d});
  EXPECT_NEAR(measure_positioning(speed_only, move, 0.0).profile_end_s, 0.625, kExact);

  // Without the profile's columns (a step demand) the profile ends at the start.
  Trace step({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa"});
  for (std::size_t k = 0; k < std::size(rows); ++k)
    step.add_row({0.125 * static_cast<double>(k), rows[k].x_m, rows[k].x_m, 0.0, 3e5, 3e5});
  const auto s = measure_positioning(step, move, 0.0);
  EXPECT_NEAR(s.profile_end_s, 0.25, kExact);
  EXPECT_NEAR(s.settled_after_profile_s, 1.0, kExact);

  // Settled before the profile ends: 0. Never settled: null.
  Trace early({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa", "y_d_dot_m_s", "y_d_ddot_m_s2"});
  Trace never({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa", "y_d_dot_m_s", "y_d_ddot_m_s2"});
  for (std::size_t k = 0; k < std::size(rows); ++k) {
    const double t = 0.125 * static_cast<double>(k);
    early.add_row({t, k >= 3 ? 0.1 : 0.0, 0.1, 0.0, 3e5, 3e5, rows[k].v_d, rows[k].a_d});
    never.add_row({t, rows[k].x_m, rows[k].x_m, 0.0, 3e5, 3e5, 0.0, 0.0});
  }
  never.add_row({1.5, 0.095, 0.095, 0.0, 3e5, 3e5, 0.0, 0.0});
  EXPECT_EQ(measure_positioning(early, move, 0.0).settled_after_profile_s, 0.0);
  const auto n = measure_positioning(never, move, 0.0);
  EXPECT_TRUE(std::isnan(n.settled_after_profile_s));
  EXPECT_TRUE(n.to_json().at("settled_after_profile_s").is_null());
}

// runs.csv, the report's comparison.csv and the claims read the figures by metric_keys():
// a figure the metrics report but the list lacks would be dropped from every table.
TEST(PositioningMetrics, TheTablesListEveryFigureTheMetricsReport) {
  std::vector<std::string> reported;
  const nlohmann::json figures = PositioningMetrics{}.to_json();
  for (auto it = figures.begin(); it != figures.end(); ++it) reported.push_back(it.key());
  std::vector<std::string> listed = metric_keys();
  std::sort(reported.begin(), reported.end());
  std::sort(listed.begin(), listed.end());
  EXPECT_EQ(listed, reported);
}

}  // namespace
}  // namespace servopneu::sim
