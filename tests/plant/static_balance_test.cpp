// Vertical axis at rest: p_a*A_a - p_b*A_b - p_atm*(A_a - A_b) equals the weight within the
// friction band (docs/twin.md, "Sanity figures").
#include <gtest/gtest.h>

#include <cmath>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

AxisParams vertical(double payload_kg) {
  AxisParams p = test::preset("dsnu25");
  p.load.inclination_deg = 90.0;
  p.load.payload_kg = payload_kg;
  p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;  // no slow drift while settling
  return p;
}

TEST(StaticBalance, VerticalAxisSettlesWhereTheChambersCarryTheWeight) {
  for (const FrictionModel friction : {FrictionModel::lugre, FrictionModel::karnopp}) {
    AxisParams p = vertical(5.0);
    p.friction.model = friction;
    AxisModel model(p);
    // Released out of balance: equal pressures cannot hold 5.2 kg.
    AxisState start;
    start.x_m = 0.1;
    start.pa_pa = 4e5;
    start.pb_pa = 4e5;
    model.set_state(start);
    test::run_open_loop(model, 2.0, [](double) { return 5.0; });
    const AxisState& s = model.state();
    const double weight_n = p.moving_mass_total_kg() * kGravityMPerS2;
    EXPECT_LT(std::abs(s.v_m_s), 1e-4);
    EXPECT_LT(s.x_m, 0.1 - 1e-3);  // it sank
    EXPECT_GT(s.x_m, 0.0);         // onto the air spring, not onto the stop
    EXPECT_NEAR(model.pneumatic_force_n(), weight_n, p.friction.static_n);
  }
}

TEST(StaticBalance, ResetAtRestHoldsAHeavyVerticalLoad) {
  AxisModel model(vertical(10.0));
  model.reset_at_rest(0.12);
  const double weight_n = model.params().moving_mass_total_kg() * kGravityMPerS2;
  EXPECT_NEAR(model.pneumatic_force_n(), weight_n, 1e-9 * weight_n);
  // The documented level: the mean of the chamber pressures is the mid-pressure.
  const double mid = 0.5 * (model.params().gas.supply_pressure_pa + kAtmosphericPressurePa);
  EXPECT_NEAR(0.5 * (model.state().pa_pa + model.state().pb_pa), mid, 1e-6 * mid);
  test::run_open_loop(model, 1.0, [](double) { return 5.0; });
  EXPECT_NEAR(model.state().x_m, 0.12, 1e-7);
  EXPECT_LT(std::abs(model.state().v_m_s), 1e-6);
}

// A load a little beyond what the supply gives: the chambers at their limits, the seal
// carries the remainder below its static friction, as it does on a piston that came to
// rest there; beyond the static friction there is no rest and the piston sinks.
double payload_beyond_supply_kg(double beyond_n) {
  AxisParams p = vertical(0.0);
  const AxisModel bare(p);
  const double up_n = (p.gas.supply_pressure_pa - p.gas.atmospheric_pressure_pa) * bare.area_a_m2();
  return (up_n + beyond_n) / kGravityMPerS2 - p.moving_mass_total_kg();
}

TEST(StaticBalance, ResetAtRestLetsTheSealCarryWhatTheSupplyCannot) {
  const AxisParams bare = vertical(0.0);
  AxisModel model(vertical(payload_beyond_supply_kg(0.9 * bare.friction.static_n)));
  model.reset_at_rest(0.12);
  EXPECT_DOUBLE_EQ(model.state().pa_pa, model.params().gas.supply_pressure_pa);
  EXPECT_DOUBLE_EQ(model.state().pb_pa, model.params().gas.atmospheric_pressure_pa);
  test::run_open_loop(model, 1.0, [](double) { return 5.0; });
  EXPECT_NEAR(model.state().x_m, 0.12, 1e-6);
  EXPECT_LT(std::abs(model.state().v_m_s), 1e-5);
}

TEST(StaticBalance, ResetAtRestCannotHoldALoadBeyondSupplyAndStaticFriction) {
  const AxisParams bare = vertical(0.0);
  AxisModel model(vertical(payload_beyond_supply_kg(1.5 * bare.friction.static_n)));
  model.reset_at_rest(0.12);
  test::run_open_loop(model, 0.5, [](double) { return 5.0; });
  EXPECT_LT(model.state().x_m, 0.12 - 1e-3);  // it sank
}

TEST(StaticBalance, ResetAtRestBalancesSpringAndPreload) {
  AxisParams p = test::preset("dsnu25");
  p.load.spring_n_per_m = 1000.0;
  p.load.spring_preload_n = 10.0;
  p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;
  AxisModel model(p);
  model.reset_at_rest(0.15);
  // The spring pushes towards the cap with 10 N + 1000 N/m * 0.15 m = 160 N.
  EXPECT_NEAR(model.pneumatic_force_n(), 160.0, 1e-6);
  test::run_open_loop(model, 0.5, [](double) { return 5.0; });
  EXPECT_NEAR(model.state().x_m, 0.15, 1e-7);
}

}  // namespace
}  // namespace servopneu::plant
