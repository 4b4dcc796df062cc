// Linear PID, nonlinear PID and PVA: derivative on the measurement, anti-windup,
// limits, feed-forward, gain schedule, dead-zone compensation, closed-loop sanity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/nonlinear_pid.hpp"
#include "firmware/control/pid.hpp"
#include "firmware/control/pva.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::TestPlant;
using servopneu::test::TestRandom;

namespace {

ControlInput<double> at(double y_d, double y, double dt = 0.002) {
  ControlInput<double> in;
  in.dt_s = dt;
  in.y_d_m = y_d;
  in.y_m = y;
  in.e_m = y_d - y;
  return in;
}

c::PidParams<double> pd_only(double kp, double kd, double tau) {
  c::PidParams<double> p;
  p.gains = {kp, 0.0, kd};
  p.shared.derivative_tau_s = tau;
  p.shared.kff_v_s_per_m = 0.0;
  return p;
}

TEST(ControlPid, NoDerivativeKickOnDemandStep) {
  c::Pid<double> pid(pd_only(10.0, 1.0, 0.0));
  EXPECT_DOUBLE_EQ(pid.update(at(0.0, 0.0)), 0.0);
  // Demand steps by 10 mm: only P reacts (derivative is on the measurement).
  EXPECT_DOUBLE_EQ(pid.update(at(0.01, 0.0)), 0.1);
  EXPECT_DOUBLE_EQ(pid.terms().d, 0.0);
}

TEST(ControlPid, FirstTickHasNoKickFromInitialPosition) {
  c::Pid<double> pid(pd_only(0.0, 1.0, 0.0));
  EXPECT_DOUBLE_EQ(pid.update(at(0.1, 0.1)), 0.0);  // y = 0.1 m from the start
  EXPECT_DOUBLE_EQ(pid.terms().d, 0.0);
}

TEST(ControlPid, DerivativeActsOnMeasuredMotionAndIsFiltered) {
  const double dt = 0.002;
  const double tau = 0.004;
  c::Pid<double> pid(pd_only(0.0, 1.0, tau));
  pid.update(at(0.0, 0.0));
  // The measurement moves by 1 um in one tick, then stays: raw derivative 5 mm/s.
  pid.update(at(0.0, 1e-6));
  const double a = std::exp(-dt / tau);
  const double v_raw = 1e-6 / dt;
  EXPECT_NEAR(pid.terms().d, -(1.0 - a) * v_raw, 1e-12);
  pid.update(at(0.0, 1e-6));
  EXPECT_NEAR(pid.terms().d, -a * (1.0 - a) * v_raw, 1e-12);  // decays with tau
  // Unfiltered: the whole raw derivative in one tick, then nothing.
  c::Pid<double> raw(pd_only(0.0, 1.0, 0.0));
  raw.update(at(0.0, 0.0));
  EXPECT_NEAR(raw.update(at(0.0, 1e-6)), -v_raw, 1e-12);
  EXPECT_NEAR(raw.update(at(0.0, 1e-6)), 0.0, 1e-12);
}

TEST(ControlPid, EstimatedVelocitySource) {
  auto p = pd_only(0.0, 2.0, 0.0);
  p.shared.derivative_source = c::DerivativeSource::estimated_velocity;
  c::Pid<double> pid(p);
  auto in = at(0.0, 0.0);
  in.v_m_s = 0.1;
  EXPECT_DOUBLE_EQ(pid.update(in), -0.2);
}

TEST(ControlPid, FeedForwardOfDemandVelocityAndAcceleration) {
  auto p = pd_only(0.0, 0.0, 0.0);
  p.shared.kff_v_s_per_m = 1.3;
  p.shared.kff_a_s2_per_m = 0.01;
  c::Pid<double> pid(p);
  auto in = at(0.0, 0.0);
  in.y_d_dot_m_s = 0.2;
  in.y_d_ddot_m_s2 = 5.0;
  EXPECT_DOUBLE_EQ(pid.update(in), 1.3 * 0.2 + 0.01 * 5.0);
  EXPECT_DOUBLE_EQ(pid.terms().ff, 1.3 * 0.2 + 0.01 * 5.0);
}

TEST(ControlPid, OutputLimit) {
  auto p = pd_only(100.0, 0.0, 0.0);
  p.shared.u_min = -0.5;
  p.shared.u_max = 0.7;
  c::Pid<double> pid(p);
  EXPECT_DOUBLE_EQ(pid.update(at(1.0, 0.0)), 0.7);
  EXPECT_TRUE(pid.terms().saturated);
  EXPECT_DOUBLE_EQ(pid.update(at(-1.0, 0.0)), -0.5);
  EXPECT_DOUBLE_EQ(pid.update(at(0.001, 0.0)), 0.1);
  EXPECT_FALSE(pid.terms().saturated);
}

c::PidParams<double> pi(double kp, double ki, c::AntiWindup aw) {
  c::PidParams<double> p;
  p.gains = {kp, ki, 0.0};
  p.shared.anti_windup = aw;
  p.shared.kff_v_s_per_m = 0.0;
  p.shared.integral_limit = 1.0;
  p.shared.back_calculation_gain_per_s = 50.0;
  return p;
}

TEST(ControlPid, ClampingStopsIntegratingWhileSaturatedSameWay) {
  // Both limits, with different magnitudes so that a swapped limit shows too.
  for (const double sign : {1.0, -1.0}) {
    SCOPED_TRACE(sign);
    auto p = pi(50.0, 100.0, c::AntiWindup::clamping);
    p.shared.u_min = -0.8;
    c::Pid<double> pid(p);
    // e = 10 mm: P alone is 0.5; the integrator grows until u saturates, then stops.
    const double limit = sign > 0 ? 1.0 : 0.8;
    for (int k = 0; k < 2000; ++k) pid.update(at(sign * 0.01, 0.0));
    const double i_sat = sign * pid.integral();
    EXPECT_GE(i_sat, limit - 0.5 - 1e-9);
    EXPECT_LT(i_sat, limit - 0.5 + 100.0 * 0.01 * 0.002 + 1e-9);  // at most one step past
    EXPECT_TRUE(pid.terms().saturated);
    for (int k = 0; k < 500; ++k) pid.update(at(sign * 0.01, 0.0));
    EXPECT_DOUBLE_EQ(sign * pid.integral(), i_sat);
    // An error of the other sign unwinds it at once.
    pid.update(at(-sign * 0.001, 0.0));
    EXPECT_LT(sign * pid.integral(), i_sat);
  }
}

TEST(ControlPid, BackCalculationTracksTheLimit) {
  c::Pid<double> pid(pi(50.0, 100.0, c::AntiWindup::back_calculation));
  for (int k = 0; k < 5000; ++k) pid.update(at(0.01, 0.0));
  // Equilibrium of di = dt*(ki*e + kt*(u_sat - u_unsat)): u_unsat - 1 = ki*e/kt.
  const double excess = 100.0 * 0.01 / 50.0;
  EXPECT_NEAR(pid.terms().u_unsat - 1.0, excess, 1e-6);
  EXPECT_NEAR(pid.integral(), 0.5 + excess, 1e-6);
}

TEST(ControlPid, AntiWindupShortensRecoveryAfterSaturation) {
  // Integral limit at its maximum so that only the anti-windup scheme differs.
  const auto overshoot = [](c::AntiWindup aw, double kt) {
    auto p = pi(20.0, 20.0, aw);
    p.shared.back_calculation_gain_per_s = kt;
    c::Pid<double> pid(p);
    TestPlant plant;
    double peak = 0.0;
    for (int k = 0; k < 3000; ++k) {
      plant.step(pid.update(plant.input<double>(0.1)));
      peak = std::max(peak, plant.y_m);
    }
    return peak - 0.1;
  };
  const double windup = overshoot(c::AntiWindup::back_calculation, 0.0);  // kt = 0: none
  const double clamp = overshoot(c::AntiWindup::clamping, 0.0);
  const double back = overshoot(c::AntiWindup::back_calculation, 50.0);
  EXPECT_GT(windup, 0.0);
  EXPECT_LT(clamp, 0.5 * windup);
  EXPECT_LT(back, 0.5 * windup);
}

TEST(ControlPid, IntegralRemovesSteadyErrorAgainstLoad) {
  c::PidParams<double> p;  // the documented defaults
  c::Pid<double> pid(p);
  TestPlant plant = TestPlant::dsnu25_like();
  plant.disturbance_u = -0.1;  // e.g. a vertical axis's weight
  // ki/kp = 0.23 1/s with the defaults: a slow integral, 40 s to remove a 15 mm error.
  for (int k = 0; k < 20000; ++k) plant.step(pid.update(plant.input<double>(0.05)));
  EXPECT_NEAR(plant.y_m, 0.05, 1e-5);
  // Without the integral the P term must hold the load: e = 0.1 / kp.
  p.gains.ki_per_m_s = 0.0;
  c::Pid<double> pd(p);
  TestPlant plant2 = TestPlant::dsnu25_like();
  plant2.disturbance_u = -0.1;
  for (int k = 0; k < 5000; ++k) plant2.step(pd.update(plant2.input<double>(0.05)));
  EXPECT_NEAR(0.05 - plant2.y_m, 0.1 / p.gains.kp_per_m, 1e-4);
}

TEST(ControlPid, NonFiniteInputLeavesStateUntouched) {
  c::Pid<double> pid(pi(10.0, 10.0, c::AntiWindup::clamping));
  pid.update(at(0.01, 0.0));
  const double i = pid.integral();
  auto bad = at(0.01, 0.0);
  bad.e_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(pid.update(bad), 0.0);
  bad = at(0.01, 0.0);
  bad.dt_s = 0.0;
  EXPECT_EQ(pid.update(bad), 0.0);
  EXPECT_EQ(pid.integral(), i);
}

TEST(ControlPid, Validation) {
  c::PidParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.gains.kp_per_m = -1.0f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.shared.u_min = 0.5f;
  p.shared.u_max = 0.5f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.shared.u_max = 1.5f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.gains.ki_per_m_s = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(c::valid(p));
}

// ---------------------------------------------------------------- nonlinear PID
TEST(ControlNonlinearPid, ScheduleEndsAndMonotone) {
  c::NonlinearPidParams<double> p;
  const auto g0 = c::scheduled_gains(p, 0.0);
  EXPECT_DOUBLE_EQ(g0.kp_per_m, p.near.kp_per_m);
  EXPECT_DOUBLE_EQ(g0.ki_per_m_s, p.near.ki_per_m_s);
  EXPECT_DOUBLE_EQ(g0.kd_s_per_m, p.near.kd_s_per_m);
  const auto gf = c::scheduled_gains(p, 20.0 * p.e_scale_m);
  EXPECT_NEAR(gf.kp_per_m, p.far.kp_per_m, 1e-9);
  EXPECT_NEAR(gf.ki_per_m_s, p.far.ki_per_m_s, 1e-9);
  // At e_scale the schedule is 1 - 1/e of the way.
  const auto gs = c::scheduled_gains(p, p.e_scale_m);
  const double w = 1.0 - std::exp(-1.0);
  EXPECT_NEAR(gs.kp_per_m, p.near.kp_per_m + (p.far.kp_per_m - p.near.kp_per_m) * w, 1e-9);
  // Symmetric in e and monotone in |e|.
  double prev = g0.kp_per_m;
  for (double e = 1e-4; e < 0.05; e += 1e-4) {
    const double kp = c::scheduled_gains(p, e).kp_per_m;
    EXPECT_DOUBLE_EQ(kp, c::scheduled_gains(p, -e).kp_per_m);
    EXPECT_LE(kp, prev);  // near > far in the defaults
    prev = kp;
  }
}

TEST(ControlNonlinearPid, DeadZoneCompensationContinuousAndBoosting) {
  c::NonlinearPidParams<double> p;
  p.near = {10.0, 0.0, 0.0};
  p.far = p.near;
  p.shared.kff_v_s_per_m = 0.0;
  p.dead_zone = 0.02;
  p.dead_zone_band = 0.01;
  c::NonlinearPid<double> npid(p);
  EXPECT_DOUBLE_EQ(npid.update(at(0.0, 0.0)), 0.0);
  // u_pre = 0.005 (half the band): half the dead zone added.
  EXPECT_NEAR(npid.update(at(0.0005, 0.0)), 0.005 + 0.01, 1e-12);
  // u_pre = 0.05 (beyond the band): the full dead zone.
  EXPECT_NEAR(npid.update(at(0.005, 0.0)), 0.05 + 0.02, 1e-12);
  EXPECT_NEAR(npid.update(at(-0.005, 0.0)), -0.07, 1e-12);
  // Continuity at 0: tiny errors give tiny commands.
  EXPECT_LT(std::fabs(npid.update(at(1e-9, 0.0))), 1e-5);
}

TEST(ControlNonlinearPid, IntegralSeparationFarFromTarget) {
  c::NonlinearPidParams<double> p;
  p.far.ki_per_m_s = 0.0;
  c::NonlinearPid<double> npid(p);
  for (int k = 0; k < 100; ++k) npid.update(at(0.2, 0.0));  // 40 e_scale away
  EXPECT_NEAR(npid.terms().i, 0.0, 1e-9);
  for (int k = 0; k < 100; ++k) npid.update(at(0.0005, 0.0));
  EXPECT_GT(npid.terms().i, 0.0);
}

TEST(ControlNonlinearPid, ReachesTargetThroughDeadBand) {
  c::NonlinearPid<double> npid;  // defaults
  TestPlant plant = TestPlant::dsnu25_like();
  plant.dead_band = 0.015;
  for (int k = 0; k < 5000; ++k) plant.step(npid.update(plant.input<double>(0.05)));
  EXPECT_NEAR(plant.y_m, 0.05, 2e-5);
}

// ---------------------------------------------------------------- PVA
TEST(ControlPva, FeedbackAndFeedForwardTerms) {
  c::PvaParams<double> p;
  p.dead_zone = 0.0;
  c::Pva<double> pva(p);
  ControlInput<double> in;
  in.e_m = 0.001;
  in.v_m_s = 0.1;
  in.a_m_s2 = 2.0;
  in.y_d_dot_m_s = 0.05;
  in.y_d_ddot_m_s2 = 1.0;
  const double expected = p.kp_per_m * 0.001 - p.kv_s_per_m * 0.1 - p.ka_s2_per_m * 2.0 +
                          p.kff_v_s_per_m * 0.05 + p.kff_a_s2_per_m * 1.0;
  EXPECT_NEAR(pva.update(in), expected, 1e-12);
}

TEST(ControlPva, ErrorFormWhenFeedForwardEqualsFeedback) {
  c::PvaParams<double> p;
  p.dead_zone = 0.0;
  p.kff_v_s_per_m = p.kv_s_per_m;
  p.kff_a_s2_per_m = p.ka_s2_per_m;
  c::Pva<double> pva(p);
  TestRandom rnd;
  for (int k = 0; k < 100; ++k) {
    ControlInput<double> in;
    in.e_m = rnd.symmetric(0.01);
    in.v_m_s = rnd.symmetric(0.5);
    in.a_m_s2 = rnd.symmetric(20.0);
    in.y_d_dot_m_s = rnd.symmetric(0.5);
    in.y_d_ddot_m_s2 = rnd.symmetric(20.0);
    const double e_dot = in.y_d_dot_m_s - in.v_m_s;
    const double e_ddot = in.y_d_ddot_m_s2 - in.a_m_s2;
    const double u = p.kp_per_m * in.e_m + p.kv_s_per_m * e_dot + p.ka_s2_per_m * e_ddot;
    EXPECT_NEAR(pva.update(in), std::clamp(u, -1.0, 1.0), 1e-12);
  }
}

TEST(ControlPva, DeadZoneAndLimit) {
  c::PvaParams<double> p;
  p.kv_s_per_m = p.ka_s2_per_m = p.kff_v_s_per_m = p.kff_a_s2_per_m = 0.0;
  p.kp_per_m = 10.0;
  p.dead_zone = 0.02;
  p.dead_zone_band = 0.0;  // hard step compensation
  p.u_limit = 0.8;
  c::Pva<double> pva(p);
  ControlInput<double> in;
  EXPECT_DOUBLE_EQ(pva.update(in), 0.0);
  in.e_m = 0.001;
  EXPECT_NEAR(pva.update(in), 0.03, 1e-12);
  in.e_m = -0.001;
  EXPECT_NEAR(pva.update(in), -0.03, 1e-12);
  in.e_m = 1.0;
  EXPECT_DOUBLE_EQ(pva.update(in), 0.8);
}

TEST(ControlPva, TracksARampWithFeedForward) {
  c::Pva<double> pva;  // defaults
  TestPlant plant = TestPlant::dsnu25_like();
  double max_err = 0.0;
  for (int k = 0; k < 1500; ++k) {
    const double t = k * plant.dt_s;
    const double yd = std::min(0.1 * t, 0.1);
    const double yd_dot = t < 1.0 ? 0.1 : 0.0;
    plant.step(pva.update(plant.input<double>(yd, yd_dot)));
    if (t > 0.3 && t < 1.0) max_err = std::max(max_err, std::fabs(yd - plant.y_m));
  }
  EXPECT_LT(max_err, 0.002);
}

// ---------------------------------------------------------------- robustness
// valve_command() turns a NaN into 0 and clamps, so a bounded output alone proves
// nothing: the state must stay finite, and the laws must still push towards the target.
TEST(ControlPidFamily, StateStaysFiniteAndLawsStillWorkAfterRandomInputs) {
  c::Pid<float> pid;
  c::NonlinearPid<float> npid;
  c::Pva<float> pva;
  TestRandom rnd;
  for (int k = 0; k < 20000; ++k) {
    const auto in = rnd.input_sometimes_non_finite<float>();
    for (const float u : {pid.update(in), npid.update(in), pva.update(in)}) {
      ASSERT_TRUE(std::isfinite(u));
      ASSERT_LE(std::fabs(u), 1.0f);
    }
    ASSERT_TRUE(std::isfinite(pid.integral())) << k;
    ASSERT_TRUE(std::isfinite(pid.filtered_velocity_m_s())) << k;
    ASSERT_TRUE(std::isfinite(npid.integral())) << k;
    ASSERT_TRUE(std::isfinite(npid.filtered_velocity_m_s())) << k;
  }
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    EXPECT_GT(sign * servopneu::test::steady_response(pid, sign * 0.2f), 0.3f);
    EXPECT_GT(sign * servopneu::test::steady_response(npid, sign * 0.2f), 0.3f);
    EXPECT_GT(sign * servopneu::test::steady_response(pva, sign * 0.2f), 0.3f);
  }
}

}  // namespace
