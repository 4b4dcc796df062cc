// Open-loop ringing after a small valve pulse against the analytic pneumatic stiffness
// K = n*(p_a*A_a^2/V_a + p_b*A_b^2/V_b) (docs/twin.md, "Sanity figures").
// Friction "none" and no valve leakage: the ringing is then the undamped air spring, which the
// analytic figure describes; with seal friction the piston would stick after a few cycles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

struct Ringing {
  double measured_hz = 0.0;
  double analytic_hz = 0.0;
  int half_periods = 0;
};

Ringing ring(double payload_kg, ThermoModel thermo, IntegratorMode mode) {
  AxisParams p = test::preset("dsnu25");
  p.load.payload_kg = payload_kg;
  p.friction.model = FrictionModel::none;
  p.valve.proportional.leakage_conductance_m3_per_s_pa = 0.0;
  p.gas.model = thermo;
  p.integrator.mode = mode;
  AxisModel model(p);
  model.reset_at_rest(0.1);
  // A 4 ms pulse of 5.4 V (a few mm of ringing), then the valve closed.
  test::run_open_loop(model, 0.004, [](double) { return 5.4; });
  test::run_open_loop(model, 0.030, [](double) { return 5.0; });  // spool back to centre

  std::vector<double> crossings_s;
  double sum_x = 0, sum_pa = 0, sum_pb = 0;
  int n = 0;
  double previous_v = model.state().v_m_s;
  for (int k = 0; k < 2000; ++k) {
    model.advance(0.0005, ActuatorCommand{5.0, 0});
    const AxisState& s = model.state();
    if ((previous_v < 0.0) != (s.v_m_s < 0.0)) {
      // Linear interpolation of the velocity zero crossing inside the period.
      const double w = previous_v / (previous_v - s.v_m_s);
      crossings_s.push_back(s.time_s - 0.0005 + w * 0.0005);
    }
    previous_v = s.v_m_s;
    sum_x += s.x_m;
    sum_pa += s.pa_pa;
    sum_pb += s.pb_pa;
    ++n;
  }
  Ringing r;
  r.half_periods = static_cast<int>(crossings_s.size()) - 1;
  if (r.half_periods < 2) return r;
  r.measured_hz = 0.5 * r.half_periods / (crossings_s.back() - crossings_s.front());
  // The stiffness at the mean state of the oscillation.
  const double x = sum_x / n, pa = sum_pa / n, pb = sum_pb / n;
  const double aa = model.area_a_m2(), ab = model.area_b_m2();
  const double exponent = thermo == ThermoModel::isothermal ? 1.0 : p.gas.alpha;
  const double k =
      exponent * (pa * aa * aa / model.volume_a_m3(x) + pb * ab * ab / model.volume_b_m3(x));
  r.analytic_hz = std::sqrt(k / p.moving_mass_total_kg()) / (2 * std::numbers::pi);
  ::testing::Test::RecordProperty("payload_" + std::to_string(payload_kg) + "_measured_hz",
                                  std::to_string(r.measured_hz));
  ::testing::Test::RecordProperty("payload_" + std::to_string(payload_kg) + "_analytic_hz",
                                  std::to_string(r.analytic_hz));
  return r;
}

TEST(PneumaticStiffness, RingingMatchesAnalyticFrequencyPolytropic) {
  const Ringing r = ring(1.0, ThermoModel::polytropic, IntegratorMode::fast);
  ASSERT_GE(r.half_periods, 6);
  EXPECT_NEAR(r.measured_hz, r.analytic_hz, 0.10 * r.analytic_hz);
  // docs/twin.md: about 8.7 Hz with 1.2 kg at mid-stroke and 4 bar; we ring at 0.1 m.
  EXPECT_GT(r.measured_hz, 6.0);
  EXPECT_LT(r.measured_hz, 12.0);
}

TEST(PneumaticStiffness, RingingMatchesAnalyticFrequencyIsothermalReference) {
  const Ringing r = ring(1.0, ThermoModel::isothermal, IntegratorMode::reference);
  ASSERT_GE(r.half_periods, 6);
  EXPECT_NEAR(r.measured_hz, r.analytic_hz, 0.10 * r.analytic_hz);
}

TEST(PneumaticStiffness, FrequencyFallsAsTheSquareRootOfTheMass) {
  const Ringing light = ring(1.0, ThermoModel::polytropic, IntegratorMode::fast);
  const Ringing heavy = ring(4.0, ThermoModel::polytropic, IntegratorMode::fast);
  ASSERT_GE(light.half_periods, 6);
  ASSERT_GE(heavy.half_periods, 4);
  EXPECT_NEAR(heavy.measured_hz, heavy.analytic_hz, 0.10 * heavy.analytic_hz);
  const double expected_ratio = std::sqrt((0.2 + 4.0) / (0.2 + 1.0));
  EXPECT_NEAR(light.measured_hz / heavy.measured_hz, expected_ratio, 0.05 * expected_ratio);
}

TEST(PneumaticStiffness, SanityFigureAtMidStroke) {
  // docs/twin.md: dsnu25, 4 bar abs in each chamber, n = 1.2, mid-stroke: K about
  // 3.5 kN/m, 8.7 Hz with 1.2 kg.
  const AxisModel model(test::preset("dsnu25"));
  const double x = 0.1, p = 4e5, aa = model.area_a_m2(), ab = model.area_b_m2();
  const double k = 1.2 * (p * aa * aa / model.volume_a_m3(x) + p * ab * ab / model.volume_b_m3(x));
  EXPECT_NEAR(k, 3.5e3, 0.1e3);
  EXPECT_NEAR(std::sqrt(k / 1.2) / (2 * std::numbers::pi), 8.7, 0.2);
}

}  // namespace
}  // namespace servopneu::plant
