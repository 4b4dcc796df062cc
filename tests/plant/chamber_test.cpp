// Filling and emptying a chamber of fixed volume against the closed-form polytropic
// result (Richer & Hurmuzlu 2000): with the volume held, dp/dt = alpha R T mdot / V, so
//   p - p0 = alpha_in  R T (m - m0) / V   while air flows in (alpha_in = 1.4, adiabatic),
//   p - p0 = alpha_out R T (m - m0) / V   while air flows out (alpha_out = 1.0),
// and a closed chamber keeps p V^alpha (alpha = 1.2). Isothermal: all three are 1.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/chamber.hpp"
#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

constexpr double kRt = kGasConstantJPerKgK * kAirTemperatureK;

GasParams gas(ThermoModel model) {
  GasParams g;
  g.model = model;
  g.temperature_k = kAirTemperatureK;
  return g;
}

TEST(Chamber, FillingAndEmptyingAFixedVolumeUseTheirOwnExponents) {
  const Chamber c(gas(ThermoModel::polytropic));
  const double v = 50e-6, p = 3e5, mdot = 2e-4;
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 0.0, mdot, 0.0), 1.4 * kRt * mdot / v, 1e-9);
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 0.0, 0.0, mdot), -1.0 * kRt * mdot / v, 1e-9);
  // Both paths open at once (spool crossing, leakage): each flow with its own exponent.
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 0.0, mdot, 0.5 * mdot), 0.9 * kRt * mdot / v, 1e-9);
  EXPECT_DOUBLE_EQ(c.polytropic_exponent(), 1.2);
}

TEST(Chamber, IsothermalForcesEveryExponentToOne) {
  const Chamber c(gas(ThermoModel::isothermal));
  const double v = 50e-6, p = 3e5, mdot = 2e-4;
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 0.0, mdot, 0.0), kRt * mdot / v, 1e-9);
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 0.0, 0.0, mdot), -kRt * mdot / v, 1e-9);
  EXPECT_NEAR(c.pressure_rate_pa_s(p, v, 1e-6, 0.0, 0.0), -p * 1e-6 / v, 1e-9);
}

TEST(Chamber, ClosedChamberCompressionKeepsPVToTheAlpha) {
  // Volume halved at a constant rate, integrated with RK4: p V^1.2 stays what it was.
  const Chamber c(gas(ThermoModel::polytropic));
  const double v0 = 100e-6, p0 = 2e5, t_end = 0.1, rate = -0.5 * v0 / t_end;
  const int steps = 1000;
  const double h = t_end / steps;
  double p = p0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * h;
    const auto f = [&](double tt, double pp) {
      return c.pressure_rate_pa_s(pp, v0 + rate * tt, rate, 0.0, 0.0);
    };
    const double k1 = f(t, p), k2 = f(t + h / 2, p + h / 2 * k1), k3 = f(t + h / 2, p + h / 2 * k2),
                 k4 = f(t + h, p + h * k3);
    p += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(p, p0 * std::pow(2.0, 1.2), 1e-6 * p0);
}

// The twin as a whole: the piston pressed into the cap-end stop by a full command to -x,
// so both volumes stay put (the stop gives a few micrometres). B fills from the supply,
// A empties to the exhaust; the pressure change per mass change is the closed form's.
struct FixedVolumeRun {
  double fill_exponent = 0;   // (pb - pb0) V_b / (R T (mb - mb0))
  double empty_exponent = 0;  // (pa - pa0) V_a / (R T (ma - ma0))
  double travel_m = 0;
  double pb_rise_pa = 0;  // still short of the supply
  double pb_short_of_supply_pa = 0;
  double pa_fall_pa = 0;  // still above atmosphere
  double pa_above_atmosphere_pa = 0;
};

FixedVolumeRun fill_and_empty(ThermoModel model) {
  AxisParams p = test::preset("dsnu25");
  p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;  // one path per chamber
  p.gas.model = model;
  AxisModel axis(p);
  axis.reset_at_rest(0.0);
  const AxisState s0 = axis.state();
  // Full spool to -x for 6 ms: both chambers halfway through their transient.
  test::run_open_loop(axis, 0.006, [](double) { return 0.0; });
  const AxisState& s = axis.state();
  const double rt = kGasConstantJPerKgK * p.gas.temperature_k;
  FixedVolumeRun r;
  r.fill_exponent =
      (s.pb_pa - s0.pb_pa) * axis.volume_b_m3(s.x_m) / (rt * (s.mass_b_kg - s0.mass_b_kg));
  r.empty_exponent =
      (s.pa_pa - s0.pa_pa) * axis.volume_a_m3(s.x_m) / (rt * (s.mass_a_kg - s0.mass_a_kg));
  r.travel_m = std::abs(s.x_m - s0.x_m);
  r.pb_rise_pa = s.pb_pa - s0.pb_pa;
  r.pa_fall_pa = s0.pa_pa - s.pa_pa;
  r.pb_short_of_supply_pa = p.gas.supply_pressure_pa - s.pb_pa;
  r.pa_above_atmosphere_pa = s.pa_pa - kAtmosphericPressurePa;
  return r;
}

TEST(Chamber, TwinFillsAndEmptiesAFixedVolumePolytropically) {
  const FixedVolumeRun r = fill_and_empty(ThermoModel::polytropic);
  EXPECT_LT(r.travel_m, 0.1e-3);   // held at the stop
  EXPECT_GT(r.pb_rise_pa, 0.5e5);  // real flow both ways, and still flowing
  EXPECT_GT(r.pb_short_of_supply_pa, 1e5);
  EXPECT_GT(r.pa_fall_pa, 1e5);
  EXPECT_GT(r.pa_above_atmosphere_pa, 0.2e5);
  EXPECT_NEAR(r.fill_exponent, 1.4, 0.01);
  EXPECT_NEAR(r.empty_exponent, 1.0, 0.01);
}

TEST(Chamber, TwinFillsAndEmptiesAFixedVolumeIsothermally) {
  const FixedVolumeRun r = fill_and_empty(ThermoModel::isothermal);
  EXPECT_NEAR(r.fill_exponent, 1.0, 0.01);
  EXPECT_NEAR(r.empty_exponent, 1.0, 0.01);
}

}  // namespace
}  // namespace servopneu::plant
