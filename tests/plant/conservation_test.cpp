// Closed valve, no leakage: the chambers keep their air, p*V^n stays constant while an
// external force profile pushes the piston (docs/twin.md, "Sanity figures").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

struct Drift {
  double max_invariant_error_a = 0.0;  // relative deviation of p_a*V_a^n
  double max_invariant_error_b = 0.0;
  double max_mass_error = 0.0;             // relative
  double max_isothermal_mass_error = 0.0;  // m vs p*V/(R*T), isothermal only
  double travel_m = 0.0;
};

Drift push(ThermoModel thermo, IntegratorMode mode) {
  AxisParams p = test::preset("dsnu25");
  p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;
  p.gas.model = thermo;
  p.integrator.mode = mode;
  // Push towards the rod end, then pull back past the start: the piston travels both ways.
  p.load.external_force_n = {{0.0, 0.0}, {0.2, 60.0}, {0.5, 60.0}, {0.8, -60.0}, {1.0, -60.0}};
  AxisModel model(p);
  model.reset_at_rest(0.1);
  const double n = thermo == ThermoModel::isothermal ? 1.0 : p.gas.alpha;
  const AxisState s0 = model.state();
  const double inv_a = s0.pa_pa * std::pow(model.volume_a_m3(s0.x_m), n);
  const double inv_b = s0.pb_pa * std::pow(model.volume_b_m3(s0.x_m), n);
  Drift d;
  double x_min = s0.x_m, x_max = s0.x_m;
  test::run_open_loop(
      model, 1.0, [](double) { return 5.0; },
      [&](const AxisModel& m) {
        const AxisState& s = m.state();
        const double va = m.volume_a_m3(s.x_m), vb = m.volume_b_m3(s.x_m);
        d.max_invariant_error_a =
            std::max(d.max_invariant_error_a, std::abs(s.pa_pa * std::pow(va, n) / inv_a - 1));
        d.max_invariant_error_b =
            std::max(d.max_invariant_error_b, std::abs(s.pb_pa * std::pow(vb, n) / inv_b - 1));
        d.max_mass_error = std::max({d.max_mass_error, std::abs(s.mass_a_kg / s0.mass_a_kg - 1),
                                     std::abs(s.mass_b_kg / s0.mass_b_kg - 1)});
        if (thermo == ThermoModel::isothermal) {
          const double rt = kGasConstantJPerKgK * p.gas.temperature_k;
          d.max_isothermal_mass_error =
              std::max(d.max_isothermal_mass_error, std::abs(s.pa_pa * va / rt / s.mass_a_kg - 1));
        }
        x_min = std::min(x_min, s.x_m);
        x_max = std::max(x_max, s.x_m);
      });
  d.travel_m = x_max - x_min;
  return d;
}

TEST(Conservation, ClosedChambersPolytropicFast) {
  const Drift d = push(ThermoModel::polytropic, IntegratorMode::fast);
  EXPECT_GT(d.travel_m, 0.01);  // the force really moved the piston
  EXPECT_LT(d.max_invariant_error_a, 1e-6);
  EXPECT_LT(d.max_invariant_error_b, 1e-6);
  EXPECT_EQ(d.max_mass_error, 0.0);  // no path is open: not one molecule moves
}

TEST(Conservation, ClosedChambersIsothermalReference) {
  const Drift d = push(ThermoModel::isothermal, IntegratorMode::reference);
  EXPECT_GT(d.travel_m, 0.01);
  EXPECT_LT(d.max_invariant_error_a, 1e-8);
  EXPECT_LT(d.max_invariant_error_b, 1e-8);
  EXPECT_EQ(d.max_mass_error, 0.0);
  EXPECT_LT(d.max_isothermal_mass_error, 1e-8);
}

TEST(Conservation, SupplyAirEndsUpInTheChambersOrTheExhaust) {
  // Valve open both ways in turn: the air drawn from the supply minus the chambers' gain is
  // what went to the exhaust, which must be positive (air only leaves through R).
  AxisParams p = test::preset("dsnu25");
  p.gas.model = ThermoModel::isothermal;
  AxisModel model(p);
  model.reset_at_rest(0.1);
  const double m0 = model.state().mass_a_kg + model.state().mass_b_kg;
  test::run_open_loop(model, 0.5, [](double t) { return t < 0.25 ? 6.0 : 4.0; });
  const AxisState& s = model.state();
  const double stored = s.mass_a_kg + s.mass_b_kg - m0;
  EXPECT_GT(s.air_from_supply_kg, 0.0);
  EXPECT_GT(s.air_from_supply_kg - stored, 0.0);
  // Isothermal: the chamber masses agree with p*V/(R*T) after all that flow.
  const double rt = kGasConstantJPerKgK * p.gas.temperature_k;
  EXPECT_NEAR(s.pa_pa * model.volume_a_m3(s.x_m) / rt, s.mass_a_kg, 1e-6 * s.mass_a_kg);
  EXPECT_NEAR(s.pb_pa * model.volume_b_m3(s.x_m) / rt, s.mass_b_kg, 1e-6 * s.mass_b_kg);
}

}  // namespace
}  // namespace servopneu::plant
