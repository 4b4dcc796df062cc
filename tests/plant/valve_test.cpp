// Proportional 5/3 valve and fast on/off valves (docs/twin.md).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "plant/onoff_valves.hpp"
#include "plant/proportional_valve.hpp"

namespace servopneu::plant {
namespace {

TEST(ProportionalValve, CommandScalingAndClamp) {
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(5.0), 0.0);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(10.0), 1.0);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(0.0), -1.0);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(7.5), 0.5);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(12.0), 1.0);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(-3.0), -1.0);
  EXPECT_DOUBLE_EQ(ProportionalValve::normalized_command(std::nan("")), 0.0);
}

TEST(ProportionalValve, PathsFollowTheSpoolSignWithOverlapAndLeakage) {
  ProportionalValveParams p;
  const ProportionalValve valve(p);
  const double leak = p.leakage_conductance_m3_per_s_pa;
  const auto centre = valve.conductances(0.0);
  EXPECT_DOUBLE_EQ(centre.supply_to_a_m3_per_s_pa, leak);
  EXPECT_DOUBLE_EQ(centre.b_to_exhaust_m3_per_s_pa, leak);
  // Inside the overlap nothing opens beyond the leakage.
  EXPECT_DOUBLE_EQ(valve.conductances(0.5 * p.overlap).supply_to_a_m3_per_s_pa, leak);

  const auto plus = valve.conductances(0.5);
  const double open =
      leak + p.sonic_conductance_max_m3_per_s_pa * (0.5 - p.overlap) / (1 - p.overlap);
  EXPECT_DOUBLE_EQ(plus.supply_to_a_m3_per_s_pa, open);
  EXPECT_DOUBLE_EQ(plus.b_to_exhaust_m3_per_s_pa, open);
  EXPECT_DOUBLE_EQ(plus.supply_to_b_m3_per_s_pa, leak);
  EXPECT_DOUBLE_EQ(plus.a_to_exhaust_m3_per_s_pa, leak);

  const auto minus = valve.conductances(-1.0);
  EXPECT_DOUBLE_EQ(minus.supply_to_b_m3_per_s_pa, leak + p.sonic_conductance_max_m3_per_s_pa);
  EXPECT_DOUBLE_EQ(minus.a_to_exhaust_m3_per_s_pa, leak + p.sonic_conductance_max_m3_per_s_pa);
  EXPECT_DOUBLE_EQ(minus.supply_to_a_m3_per_s_pa, leak);
}

TEST(ProportionalValve, SpoolIsSecondOrderAtItsNaturalFrequency) {
  ProportionalValveParams p;
  const ProportionalValve valve(p);
  // Undamped part: at rest away from the command the acceleration is w_n^2 * error.
  const double wn = 2 * std::numbers::pi * p.natural_frequency_hz;
  EXPECT_NEAR(valve.spool_acceleration_per_s2(0.0, 0.0, 0.5), wn * wn * 0.5, 1e-6);
  EXPECT_NEAR(valve.spool_acceleration_per_s2(0.5, 1.0, 0.5), -2 * p.damping_ratio * wn, 1e-9);
}

TEST(OnOffValves, DelayThenFirstOrderRise) {
  OnOffValveParams p;  // 3 ms delay, 2 ms 10-90 % rise
  OnOffValves valves(p);
  valves.reset(0, 0.0);
  valves.command(0b0001, 0.010);
  EXPECT_DOUBLE_EQ(valves.opening(0, 0.0129), 0.0);
  EXPECT_DOUBLE_EQ(valves.next_switch_after(0.010), 0.013);
  const double tau = p.rise_time_s / std::log(9.0);
  EXPECT_NEAR(valves.opening(0, 0.013 + tau), 1.0 - std::exp(-1.0), 1e-12);
  // 10 % and 90 % points are rise_time apart.
  const double t10 = 0.013 + tau * std::log(1 / 0.9);
  EXPECT_NEAR(valves.opening(0, t10 + p.rise_time_s), 0.9, 1e-9);
  EXPECT_DOUBLE_EQ(valves.opening(1, 0.02), 0.0);  // other valves untouched
  EXPECT_NEAR(valves.conductances(0.05).supply_to_a_m3_per_s_pa, p.sonic_conductance_m3_per_s_pa,
              1e-6 * p.sonic_conductance_m3_per_s_pa);
  // Closing again: the fall starts from the opening reached at the switching instant.
  valves.command(0b0000, 0.014);
  const double at_close = valves.opening(0, 0.017);
  valves.forget_before(0.016);
  EXPECT_NEAR(valves.opening(0, 0.017), at_close, 1e-15);
  EXPECT_NEAR(valves.opening(0, 0.017 + tau), at_close * std::exp(-1.0), 1e-12);
}

TEST(OnOffValves, RampRise) {
  OnOffValveParams p;
  p.ramp_rise = true;
  p.switching_delay_s = 0.002;
  p.rise_time_s = 0.004;
  OnOffValves valves(p);
  valves.reset(0b1000, 0.0);
  EXPECT_DOUBLE_EQ(valves.opening(3, 0.0), 1.0);
  valves.command(0b0100, 0.0);
  EXPECT_DOUBLE_EQ(valves.opening(2, 0.003), 0.25);
  EXPECT_DOUBLE_EQ(valves.opening(3, 0.003), 0.75);
  EXPECT_DOUBLE_EQ(valves.opening(2, 0.010), 1.0);
  EXPECT_DOUBLE_EQ(valves.opening(3, 0.010), 0.0);
}

}  // namespace
}  // namespace servopneu::plant
