// Extreme inputs: the piston never passes the end stops, no NaN, no negative pressure
// (random valve sequences, 7 bar, 10 kg, vertical, every axis and actuator).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "plant/chamber.hpp"
#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

// Deepest cushion compression allowed: the stop spring (1e7 N/m) absorbs a 10 kg piston at
// full speed within a few mm; beyond 5 mm the piston would have gone through.
constexpr double kMaxPenetrationM = 5e-3;

struct Case {
  std::string preset;
  double payload_kg;
  double inclination_deg;
  ActuatorKind actuator;
  IntegratorMode mode;
};

std::string name(const Case& c) {
  return c.preset + " " + std::to_string(c.payload_kg) + " kg " +
         std::to_string(c.inclination_deg) + " deg " +
         (c.actuator == ActuatorKind::onoff ? "onoff" : "proportional") +
         (c.mode == IntegratorMode::reference ? " reference" : " fast");
}

void hammer(const Case& c, unsigned seed, double& deepest_m) {
  AxisParams p = test::preset(c.preset);
  p.load.payload_kg = c.payload_kg;
  p.load.inclination_deg = c.inclination_deg;
  p.gas.supply_pressure_pa = 7e5 + kAtmosphericPressurePa;
  p.valve.kind = c.actuator;
  p.integrator.mode = c.mode;
  AxisModel model(p);
  model.reset_at_rest(0.5 * p.cylinder.stroke_m);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> volts(-1.0, 11.0);  // beyond the range on purpose
  std::uniform_int_distribution<int> hold_ticks(1, 150);
  std::uniform_int_distribution<int> mask(0, 15);
  std::bernoulli_distribution full(0.5);
  ActuatorCommand command;
  int remaining = 0;
  const double stroke = p.cylinder.stroke_m;
  for (int tick = 0; tick < 1000; ++tick) {
    if (remaining-- <= 0) {
      remaining = hold_ticks(rng);
      // Half of the time slam the valve fully open one way or the other.
      command.valve_volts = full(rng) ? (volts(rng) > 5.0 ? 10.0 : 0.0) : volts(rng);
      command.onoff_mask = static_cast<std::uint8_t>(mask(rng));
    }
    model.advance(0.002, command);
    const AxisState& s = model.state();
    ASSERT_TRUE(std::isfinite(s.x_m) && std::isfinite(s.v_m_s) && std::isfinite(s.pa_pa) &&
                std::isfinite(s.pb_pa) && std::isfinite(s.bristle_z_m))
        << name(c) << " tick " << tick;
    ASSERT_GE(s.pa_pa, kPressureFloorPa) << name(c);
    ASSERT_GE(s.pb_pa, kPressureFloorPa) << name(c);
    ASSERT_GE(s.mass_a_kg, 0.0);
    ASSERT_GE(s.mass_b_kg, 0.0);
    ASSERT_LE(std::abs(s.spool), 1.0);
    ASSERT_GT(s.x_m, -kMaxPenetrationM) << name(c) << " tick " << tick;
    ASSERT_LT(s.x_m, stroke + kMaxPenetrationM) << name(c) << " tick " << tick;
    deepest_m = std::max({deepest_m, -s.x_m, s.x_m - stroke});
    // Above the supply only transiently (a slamming piston compresses a closed chamber).
    ASSERT_LT(s.pa_pa, 4.0 * p.gas.supply_pressure_pa) << name(c);
    ASSERT_LT(s.pb_pa, 4.0 * p.gas.supply_pressure_pa) << name(c);
  }
}

TEST(Robustness, RandomValveSequencesNeverPassTheStops) {
  double deepest_m = 0.0;
  unsigned seed = 1;
  for (const std::string preset : {"dsnu25", "dnc32", "dgpl25"}) {
    for (const double payload : {0.0, 10.0}) {
      for (const double inclination : {0.0, 90.0}) {
        for (const ActuatorKind actuator : {ActuatorKind::proportional, ActuatorKind::onoff}) {
          hammer({preset, payload, inclination, actuator, IntegratorMode::fast}, seed++, deepest_m);
        }
      }
    }
  }
  RecordProperty("deepest_penetration_um", static_cast<int>(deepest_m * 1e6));
  EXPECT_GT(deepest_m, 0.0);  // the sequences did drive the piston into the stops
}

TEST(Robustness, ReferenceIntegratorSurvivesTheSameAbuse) {
  double deepest_m = 0.0;
  hammer({"dsnu25", 10.0, 90.0, ActuatorKind::proportional, IntegratorMode::reference}, 7,
         deepest_m);
  hammer({"dsnu25", 0.0, 0.0, ActuatorKind::onoff, IntegratorMode::reference}, 8, deepest_m);
  EXPECT_GT(deepest_m, 0.0);
}

TEST(Robustness, FullValveAtSevenBarWithTenKilogramsIntoEachStop) {
  for (const double inclination : {0.0, 90.0}) {
    AxisParams p = test::preset("dsnu25");
    p.load.payload_kg = 10.0;
    p.load.inclination_deg = inclination;
    p.gas.supply_pressure_pa = 7e5 + kAtmosphericPressurePa;
    AxisModel model(p);
    model.reset_at_rest(0.1);
    double v_max = 0.0, x_min = 1.0, x_max = -1.0;
    test::run_open_loop(
        model, 1.0, [](double t) { return t < 0.5 ? 10.0 : 0.0; },
        [&](const AxisModel& m) {
          v_max = std::max(v_max, std::abs(m.state().v_m_s));
          x_min = std::min(x_min, m.state().x_m);
          x_max = std::max(x_max, m.state().x_m);
        });
    EXPECT_GT(v_max, 1.0);  // a real impact
    EXPECT_GT(x_min, -kMaxPenetrationM);
    EXPECT_LT(x_max, p.cylinder.stroke_m + kMaxPenetrationM);
    EXPECT_LT(x_min, 0.0);                  // it did reach the cap-end stop ...
    EXPECT_GT(x_max, p.cylinder.stroke_m);  // ... and the rod-end stop
    // Resting on the cap-end stop at the end, compressed by the load only (um, not mm).
    EXPECT_NEAR(model.state().x_m, 0.0, 1e-4);
  }
}

TEST(Robustness, OversizedFastStepIsLimitedToTheStableStep) {
  AxisParams p = test::preset("dsnu25");
  p.integrator.fast_step_s = 2e-3;  // one step per tick would be unstable on the stops
  AxisModel model(p);
  EXPECT_LT(model.fast_step_s(), 5e-4);
  model.reset_at_rest(0.1);
  test::run_open_loop(model, 1.0, [](double t) { return t < 0.5 ? 10.0 : 0.0; });
  EXPECT_TRUE(std::isfinite(model.state().x_m));
  EXPECT_NEAR(model.state().x_m, 0.0, 1e-4);
}

}  // namespace
}  // namespace servopneu::plant
