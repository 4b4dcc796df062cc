// The AxisModel uses the actuator and flow model its parameters select.
#include <gtest/gtest.h>

#include <cmath>

#include "plant/orifice_flow.hpp"
#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

double model_supply_pa() {
  return AxisParams{}.gas.supply_pressure_pa;
}

TEST(ActuatorSelection, OnOffValvesMoveThePistonAfterTheirDelay) {
  AxisParams p = test::preset("dsnu25");
  p.valve.kind = ActuatorKind::onoff;
  AxisModel model(p);
  model.reset_at_rest(0.1);
  // P->A and B->R open: towards the rod end, but not before the 3 ms switching delay.
  model.advance(0.002, ActuatorCommand{5.0, 0b1001});
  EXPECT_DOUBLE_EQ(model.state().onoff_opening[0], 0.0);
  EXPECT_NEAR(model.state().x_m, 0.1, 1e-9);
  for (int k = 0; k < 20; ++k) model.advance(0.002, ActuatorCommand{5.0, 0b1001});
  EXPECT_GT(model.state().onoff_opening[0], 0.99);
  EXPECT_GT(model.state().onoff_opening[3], 0.99);
  EXPECT_DOUBLE_EQ(model.state().onoff_opening[1], 0.0);
  EXPECT_GT(model.state().x_m, 0.11);
  // P->B and A->R: back towards the cap.
  const double x_turn = model.state().x_m;
  for (int k = 0; k < 40; ++k) model.advance(0.002, ActuatorCommand{5.0, 0b0110});
  EXPECT_LT(model.state().x_m, x_turn - 0.01);
  // The proportional command is ignored by this actuator.
  EXPECT_DOUBLE_EQ(model.state().spool, 0.0);
}

TEST(ActuatorSelection, FlowModelSelectsTheSubsonicCurve) {
  // Valve fully open into chamber A at 5 bar abs: r = 0.715 is subsonic for both forms, and
  // the nozzle form (choked to 0.528) passes more than ISO's b = 0.25 ellipse there.
  const auto inflow = [](FlowModel flow) {
    AxisParams p = test::preset("dsnu25");
    p.valve.flow_model = flow;
    p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;
    AxisModel model(p);
    AxisState s;
    s.x_m = 0.1;
    s.pa_pa = 5.013e5;
    s.pb_pa = 3e5;
    s.spool = 1.0;
    model.set_state(s);
    return model.outputs().mdot_a_kg_s;
  };
  const double r = 5.013e5 / model_supply_pa();
  OrificeFlowParams iso_params, nozzle_params;
  nozzle_params.model = FlowModel::nozzle;
  const double expected_ratio =
      OrificeFlow(nozzle_params).normalized_flow(r) / OrificeFlow(iso_params).normalized_flow(r);
  EXPECT_GT(expected_ratio, 1.1);
  EXPECT_NEAR(inflow(FlowModel::nozzle) / inflow(FlowModel::iso6358), expected_ratio, 1e-9);
}

TEST(ActuatorSelection, InclinationCarriesTheWeightComponent) {
  AxisParams p = test::preset("dsnu25");
  p.load.inclination_deg = 30.0;
  p.load.payload_kg = 3.0;
  AxisModel model(p);
  model.reset_at_rest(0.1);
  EXPECT_NEAR(model.pneumatic_force_n(), 3.2 * kGravityMPerS2 * 0.5, 1e-9);
}

}  // namespace
}  // namespace servopneu::plant
