// The product law's flow gain per direction predicted from the declared load, without
// pressure sensors (smc_load_pressures.hpp, AxisLoad in pneumatic_axis_model.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <utility>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_flow_gain.hpp"
#include "firmware/control/smc_load_pressures.hpp"
#include "tests/firmware/axis_model_fixtures.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

// The dsnu25 at 4 bar gauge with the product grid's spring: 2 kN/m relaxed at 100 mm.
c::PneumaticAxisModel<float> four_bar() {
  return servopneu::test::dsnu25_at_four_bar();
}
c::AxisLoad<float> grid_spring() {
  c::AxisLoad<float> l;
  l.spring_n_per_m = 2000.0f;
  l.spring_rest_position_m = 0.1f;
  return l;
}

float pressure_force_n(const c::PneumaticAxisModel<float>& m, c::ChamberPressures<float> p) {
  return c::pressure_force_n(m, p.a_pa, p.b_pa);
}

TEST(ProductSmcLoadPressures, TheDeclaredLoadsForceIsTheSpringAndGravityOnTheModelMass) {
  auto m = four_bar();
  auto l = grid_spring();
  // 70 mm below the spring's rest it pushes towards +x with 140 N; at its rest nothing.
  EXPECT_NEAR(c::load_force_n(m, l, 0.03f), 140.0f, 1e-3f);
  EXPECT_NEAR(c::load_force_n(m, l, 0.1f), 0.0f, 1e-4f);
  l.spring_preload_n = 10.0f;  // a preload pushes towards -x
  EXPECT_NEAR(c::load_force_n(m, l, 0.1f), -10.0f, 1e-4f);
  // Vertical, rod up: the moving mass (payload included) weighs towards -x.
  c::AxisLoad<float> vertical;
  vertical.inclination_deg = 90.0f;
  m.moving_mass_kg = 10.2f;
  EXPECT_NEAR(c::load_force_n(m, vertical, 0.1f), -10.2f * 9.80665f, 1e-3f);
  EXPECT_FALSE(c::load_declared(c::AxisLoad<float>{}));
  EXPECT_TRUE(c::load_declared(vertical));
  c::AxisLoad<float> bad;
  bad.spring_n_per_m = -1.0f;
  EXPECT_FALSE(c::valid(bad));
  bad = {};
  bad.inclination_deg = 120.0f;
  EXPECT_FALSE(c::valid(bad));
}

// At 30 mm the twin, reset at rest with the mean at mid-pressure, holds the spring with A at
// 1.289 bar and B at 4.737 bar absolute (docs/product-law-log.md, "Spring loads").
TEST(ProductSmcLoadPressures, RestPressuresCarryTheLoadAtTheMeanPressure) {
  const auto m = four_bar();
  const float load_n = c::load_force_n(m, grid_spring(), 0.03f);
  const auto p = c::rest_chamber_pressures(m, load_n);
  EXPECT_NEAR(p.a_pa, 1.289e5f, 0.002e5f);
  EXPECT_NEAR(p.b_pa, 4.737e5f, 0.002e5f);
  EXPECT_NEAR((p.a_pa + p.b_pa) / 2.0f, (m.supply_pa + m.atmospheric_pa) / 2.0f, 1.0f);
  EXPECT_NEAR(pressure_force_n(m, p), -load_n, 1e-2f);
  // Without a load both at the mean (less the rod's share of the atmosphere's force).
  const auto none = c::rest_chamber_pressures(m, 0.0f);
  EXPECT_NEAR(pressure_force_n(m, none), 0.0f, 1e-2f);
  // Up to the supply's reach (pulling: (p_s - p_atm) A_b, 165 N here; pushing:
  // (p_s - p_atm) A_a, 196 N) the chambers balance the load; beyond it they sit at their
  // limits.
  const auto areas = c::piston_areas(m);
  const float pull_n = (m.supply_pa - m.atmospheric_pa) * areas.b_m2;
  const float push_n = (m.supply_pa - m.atmospheric_pa) * areas.a_m2;
  for (float load : {0.99f * pull_n, -0.99f * push_n}) {
    const auto q = c::rest_chamber_pressures(m, load);
    EXPECT_NEAR(pressure_force_n(m, q), -load, 1e-2f) << load;
    EXPECT_GE(q.a_pa, m.atmospheric_pa);
    EXPECT_LE(q.b_pa, m.supply_pa);
  }
  const auto heavy = c::rest_chamber_pressures(m, 250.0f);
  EXPECT_FLOAT_EQ(heavy.a_pa, m.atmospheric_pa);
  EXPECT_FLOAT_EQ(heavy.b_pa, m.supply_pa);
  EXPECT_NEAR(pressure_force_n(m, heavy), -pull_n, 1e-2f);
  const auto pushed = c::rest_chamber_pressures(m, -230.0f);
  EXPECT_FLOAT_EQ(pushed.a_pa, m.supply_pa);
  EXPECT_FLOAT_EQ(pushed.b_pa, m.atmospheric_pa);
  EXPECT_NEAR(pressure_force_n(m, pushed), push_n, 1e-2f);
}

TEST(ProductSmcLoadPressures, TheAssistedDirectionIsScaledDownTheOpposedUpBounded) {
  const auto m = four_bar();
  c::LoadPressuresParams<float> p;
  p.max_upscale = 100.0f;
  const float y = 0.03f;
  const float up = c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, 0.1f);
  const float down = c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, -0.1f);
  // The spring pushes towards +x here: +u fills A from near atmosphere (about twice the
  // speed), -u fills B near supply (about half).
  EXPECT_LT(up, 0.7f);
  EXPECT_GT(down, 1.5f);
  // The same ratio as the measured-pressure flow gain's, relative to the unloaded axis's.
  const auto p_rest = c::rest_chamber_pressures(m, c::load_force_n(m, grid_spring(), y));
  const auto loaded = c::directional_speed_gain(m, y, p_rest.a_pa, p_rest.b_pa);
  const float mean = (m.supply_pa + m.atmospheric_pa) / 2.0f;
  const auto unloaded = c::directional_speed_gain(m, y, mean, mean);
  EXPECT_NEAR(up, unloaded.plus_m_s / loaded.plus_m_s, 1e-4f);
  EXPECT_NEAR(down, unloaded.minus_m_s / loaded.minus_m_s, 1e-3f * down);
  // The spring's rate in parallel with the air spring: less speed per command either way.
  p.spring_stiffness = true;
  EXPECT_GT(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, 0.1f), up);
  EXPECT_GT(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, -0.1f), down);
  p.spring_stiffness = false;
  // Bounds: the upscale by max_upscale and the flow gain's max_ratio, the downscale by it.
  p.max_upscale = 1.2f;
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, -0.1f), 1.2f);
  EXPECT_NEAR(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, 0.1f), up, 1e-6f);
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 1.1f, y, -0.1f), 1.1f);
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 1.1f, y, 0.1f), 1.0f / 1.1f);
  // By what the reaching bandwidth leaves of the loop gain (at least 1).
  p.max_upscale = 100.0f;
  p.upscale_bandwidth_factor = 1.0f;
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, -0.1f, 1.3f), 1.3f);
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 100.0f, y, -0.1f, 0.5f), 1.0f);
  c::LoadPressuresParams<float> bad;
  bad.max_upscale = 0.5f;
  EXPECT_FALSE(c::valid(bad));
}

TEST(ProductSmcLoadPressures, OneWhenOffWithoutADeclaredLoadOrWithoutACommand) {
  const auto m = four_bar();
  c::LoadPressuresParams<float> p;
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, c::AxisLoad<float>{}, m, 4.0f, 0.03f, 0.1f), 1.0f);
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, c::AxisLoad<float>{}, m, 4.0f, 0.03f, -0.1f), 1.0f);
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 4.0f, 0.03f, 0.0f), 1.0f);
  p.enabled = false;
  EXPECT_FLOAT_EQ(c::load_flow_gain_scale(p, grid_spring(), m, 4.0f, 0.03f, 0.1f), 1.0f);
}

// The law without pressure readings and with the load declared: its command beyond the
// overlap compensation is the one without the part times the predicted scale; without a
// declared load the command is the law's as before.
TEST(ProductSmc, LoadFlowGainScalesTheCommandWithoutPressureSensors) {
  for (float target : {0.035f, 0.025f}) {
    auto run = [&](bool enabled, c::AxisLoad<float> load) {
      c::ProductSmc<float> law;
      law.params().model = four_bar();
      law.params().fine.enabled = false;
      law.params().load = load;
      law.params().load_flow_gain.enabled = enabled;
      ControlInput<float> in;
      in.y_m = 0.03f;
      in.y_d_m = target;
      in.e_m = target - in.y_m;
      in.has_pressures = false;
      const float u = law.update(in);
      return std::make_pair(u, law.signals().flow_scale);
    };
    const auto [u_off, scale_off] = run(false, grid_spring());
    const auto [u_on, scale] = run(true, grid_spring());
    const auto [u_unloaded, scale_unloaded] = run(true, c::AxisLoad<float>{});
    EXPECT_FLOAT_EQ(scale_off, 1.0f);
    EXPECT_FLOAT_EQ(scale_unloaded, 1.0f);
    EXPECT_FLOAT_EQ(u_unloaded, u_off);
    const float dir = target > 0.03f ? 1.0f : -1.0f;
    servopneu::test::expect_scaled_beyond_overlap(u_off, u_on, scale, dir, target);
    if (dir > 0)
      EXPECT_LT(scale, 0.7f);  // assisted by the spring: less command
    else
      EXPECT_GT(scale, 1.4f);  // against the spring: more command
  }
}

// With pressure readings the measured pressures' scale wins over the prediction.
TEST(ProductSmc, MeasuredPressuresWinOverTheLoadsPrediction) {
  c::ProductSmc<float> law;
  law.params().model = four_bar();
  law.params().fine.enabled = false;
  law.params().load = grid_spring();
  ControlInput<float> in;
  in.y_m = 0.03f;
  in.y_d_m = 0.025f;
  in.e_m = in.y_d_m - in.y_m;
  in.has_pressures = true;
  const float mean = (law.params().model.supply_pa + law.params().model.atmospheric_pa) / 2.0f;
  in.pa_pa = mean;  // measured: unloaded
  in.pb_pa = mean;
  law.update(in);
  const float measured = c::flow_gain_scale(law.params().flow_gain, law.params().model, 0.03f, true,
                                            mean, mean, -0.1f);
  EXPECT_NEAR(law.signals().flow_scale, measured, 0.02f);
  EXPECT_LT(law.signals().flow_scale, 1.4f);
}

}  // namespace
