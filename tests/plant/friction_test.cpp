// Seal friction: LuGre steady state, Karnopp stick band, and stick-slip of the whole axis at
// low demanded speed (the behaviour the thesis fights).
#include "plant/friction.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

TEST(Friction, StribeckCurve) {
  const FrictionParams p;
  const Friction f(p, 1.0);
  EXPECT_DOUBLE_EQ(f.stribeck_n(0.0), p.static_n);
  EXPECT_NEAR(f.stribeck_n(p.stribeck_m_per_s),
              p.coulomb_n + (p.static_n - p.coulomb_n) / std::numbers::e, 1e-12);
  EXPECT_NEAR(f.stribeck_n(-1.0), p.coulomb_n, 1e-12);
}

TEST(Friction, LugreSteadyStateIsStribeckPlusViscous) {
  const FrictionParams p;
  const Friction f(p, 1.0);
  for (const double v : {-0.5, -0.005, 0.002, 0.02, 0.3}) {
    // Steady bristle: dz/dt = 0 at z = g(v)*sign(v)/sigma_0.
    const double z = std::copysign(f.stribeck_n(v), v) / p.bristle_stiffness_n_per_m;
    const FrictionForce out = f.evaluate(v, z, 0.0);
    EXPECT_NEAR(out.bristle_rate_m_s, 0.0, 1e-12);
    EXPECT_NEAR(out.force_n, std::copysign(f.stribeck_n(v), v) + p.viscous_n_s_per_m * v, 1e-9);
  }
}

TEST(Friction, LugreDefaultDampingIsCritical) {
  const FrictionParams p;
  const Friction f(p, 1.2);
  EXPECT_NEAR(f.bristle_damping_n_s_per_m(), 2 * std::sqrt(p.bristle_stiffness_n_per_m * 1.2),
              1e-9);
}

TEST(Friction, KarnoppHoldsUpToStaticThenSlides) {
  FrictionParams p;
  p.model = FrictionModel::karnopp;
  const Friction f(p, 1.0);
  EXPECT_DOUBLE_EQ(f.evaluate(0.0, 0.0, 10.0).force_n, 10.0);        // held: no acceleration
  EXPECT_DOUBLE_EQ(f.evaluate(0.0, 0.0, 40.0).force_n, p.static_n);  // breaks away
  EXPECT_NEAR(f.evaluate(0.1, 0.0, 0.0).force_n, p.coulomb_n + p.viscous_n_s_per_m * 0.1, 1e-9);
}

struct Motion {
  int stick_phases = 0;  // a stop (|v| < 0.1 mm/s) after moving
  double peak_speed_m_s = 0.0;
  double mean_speed_m_s = 0.0;
};

// The valve opened just beyond its overlap: a demanded speed of a few mm/s.
Motion creep(double static_n) {
  AxisParams p = test::preset("dsnu25");
  p.load.payload_kg = 1.0;
  p.friction.static_n = static_n;
  AxisModel model(p);
  model.reset_at_rest(0.05);
  test::run_open_loop(model, 0.2, [](double) { return 5.08; });  // start-up transient
  const double x0 = model.state().x_m;
  Motion m;
  bool stuck = true;
  test::run_open_loop(
      model, 2.0, [](double) { return 5.08; },
      [&](const AxisModel& a) {
        const double v = a.state().v_m_s;
        m.peak_speed_m_s = std::max(m.peak_speed_m_s, std::abs(v));
        const bool now_stuck = std::abs(v) < 1e-4;
        if (now_stuck && !stuck) ++m.stick_phases;
        stuck = now_stuck;
      });
  m.mean_speed_m_s = (model.state().x_m - x0) / 2.0;
  return m;
}

TEST(Friction, StickSlipAtLowDemandedSpeedWithStribeck) {
  const Motion m = creep(FrictionParams{}.static_n);
  RecordProperty("stick_phases", m.stick_phases);
  RecordProperty("peak_mm_s", static_cast<int>(m.peak_speed_m_s * 1e3));
  RecordProperty("mean_mm_s", static_cast<int>(m.mean_speed_m_s * 1e3));
  EXPECT_GT(m.mean_speed_m_s, 1e-3);  // it does travel
  EXPECT_GE(m.stick_phases, 4);       // ... in bursts with stops in between
  EXPECT_GT(m.peak_speed_m_s, 4.0 * m.mean_speed_m_s);
}

TEST(Friction, NoStickSlipWithoutTheStribeckDrop) {
  // The same run with F_s = F_c: the creep is smooth, so the bursts above come from the
  // Stribeck drop and not from the integrator.
  const Motion m = creep(FrictionParams{}.coulomb_n);
  EXPECT_GT(m.mean_speed_m_s, 1e-3);
  EXPECT_EQ(m.stick_phases, 0);
  EXPECT_LT(m.peak_speed_m_s, 2.0 * m.mean_speed_m_s);
}

}  // namespace
}  // namespace servopneu::plant
