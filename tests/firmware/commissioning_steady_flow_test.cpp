// The steady-motion flow balance the commissioning routine takes the valve conductance and
// the rest air spring from (firmware/commissioning/steady_flow.hpp): the pressures it gives
// satisfy the ISO 6358 flow equations they come from, the conductance is found again from
// the two directions' forces, and it is not the mid-pressure linearization's (about a
// third lower), which the routine used before.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/commissioning/steady_flow.hpp"

namespace servopneu::test {
namespace {

using fw::commissioning::conductance_from_steady_motion;
using fw::commissioning::kChargingIndex;
using fw::commissioning::kDischargingIndex;
using fw::commissioning::steady_force_n;
using fw::commissioning::steady_pressures;

fw::control::PneumaticAxisModel<double> dsnu25() {
  fw::control::PneumaticAxisModel<double> m{};
  m.bore_m = 0.025;
  m.rod_m = 0.010;
  m.stroke_m = 0.2;
  m.dead_volume_a_m3 = 5e-6;
  m.dead_volume_b_m3 = 5e-6;
  m.supply_pa = 7.0e5;
  m.atmospheric_pa = 1.01325e5;
  m.valve_conductance_m3_per_s_pa = 1.4e-8;
  m.valve_critical_ratio = 0.25;
  m.polytropic_index = 1.2;
  m.temperature_k = 293.15;
  m.moving_mass_kg = 1.0;
  return m;
}

double phi(double r, double b) {
  if (r <= b) return 1;
  if (r >= 1) return 0;
  const double x = (r - b) / (1 - b);
  return std::sqrt(1 - x * x);
}

TEST(CommissioningSteadyFlow, PressuresSatisfyTheFlowBalance) {
  const auto m = dsnu25();
  const double c = m.valve_conductance_m3_per_s_pa, kv = 0.9, rt = 287 * m.temperature_k;
  const double area_a = M_PI * 0.025 * 0.025 / 4, area_b = area_a - M_PI * 0.01 * 0.01 / 4;
  for (const int dir : {1, -1}) {
    const auto p = steady_pressures(m, kv, dir, c);
    ASSERT_TRUE(p.valid);
    const double fed = dir > 0 ? p.pa_pa : p.pb_pa, exhausting = dir > 0 ? p.pb_pa : p.pa_pa;
    const double fed_area = dir > 0 ? area_a : area_b, exhaust_area = dir > 0 ? area_b : area_a;
    EXPECT_GT(fed, m.atmospheric_pa);
    EXPECT_LT(fed, m.supply_pa);
    EXPECT_GT(exhausting, m.atmospheric_pa);
    // Mass flows per opening against the volume growth per opening (K_v per unit opening).
    const double in = c * 1.185 * m.supply_pa * phi(fed / m.supply_pa, 0.25);
    EXPECT_NEAR(in, m.polytropic_index / kChargingIndex * fed * fed_area * kv / rt, 1e-6 * in);
    const double out = c * 1.185 * exhausting * phi(m.atmospheric_pa / exhausting, 0.25);
    EXPECT_NEAR(out, m.polytropic_index / kDischargingIndex * exhausting * exhaust_area * kv / rt,
                1e-6 * out);
  }
  // More speed per opening than the valve can pass: no steady state.
  EXPECT_FALSE(steady_pressures(m, 1e3, 1, c).valid);
}

TEST(CommissioningSteadyFlow, ConductanceFoundAgainFromBothDirections) {
  auto m = dsnu25();
  for (const double c_true : {4e-9, 1.4e-8, 5.7e-8}) {
    for (const double kv : {0.3, 1.0, 2.5}) {
      const auto up = steady_pressures(m, kv, 1, c_true);
      const auto down = steady_pressures(m, kv * 0.9, -1, c_true);
      if (!up.valid || !down.valid) continue;
      const double friction_n = (steady_force_n(m, up) - steady_force_n(m, down)) / 2;
      if (friction_n <= 0) continue;
      const double c = conductance_from_steady_motion(m, kv, kv * 0.9, friction_n);
      EXPECT_NEAR(c, c_true, 1e-6 * c_true) << c_true << " at K_v " << kv;
      // The model's own conductance does not enter: the data sheet may name another valve.
      m.valve_conductance_m3_per_s_pa = 1e-9;
      EXPECT_NEAR(conductance_from_steady_motion(m, kv, kv * 0.9, friction_n), c, 1e-12 * c);
      m.valve_conductance_m3_per_s_pa = 1.4e-8;
    }
  }
  // A friction no conductance gives (more than the supply can hold): none.
  EXPECT_EQ(conductance_from_steady_motion(m, 1.0, 1.0, 1e5), 0.0);
}

// The earlier figure: the conductance that makes the mid-pressure linearization's K_v the
// measured (steady) one. On the steady state of this model it reads 25-45 % low.
TEST(CommissioningSteadyFlow, MidPressureScalingReadsTheConductanceLow) {
  auto m = dsnu25();
  const double c_true = 1.4e-8;
  m.valve_conductance_m3_per_s_pa = c_true;
  const double kv_linear = fw::control::operating_point(m, 0.1).velocity_gain_m_s;
  // The steady K_v at a friction of 20 N: where the two directions' forces differ by 40 N.
  double lo = 0.01, hi = kv_linear * 2;
  for (int i = 0; i < 80; ++i) {
    const double kv = (lo + hi) / 2;
    const auto up = steady_pressures(m, kv, 1, c_true);
    const auto down = steady_pressures(m, kv, -1, c_true);
    const bool enough =
        up.valid && down.valid && steady_force_n(m, up) - steady_force_n(m, down) > 40;
    (enough ? lo : hi) = kv;
  }
  const double kv_steady = lo;
  const double scaled = c_true * kv_steady / kv_linear;
  EXPECT_LT(scaled, 0.75 * c_true);
  EXPECT_NEAR(conductance_from_steady_motion(m, kv_steady, kv_steady, 20.0), c_true, 1e-4 * c_true);
}

}  // namespace
}  // namespace servopneu::test
