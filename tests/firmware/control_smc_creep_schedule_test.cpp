// The product law's gains scheduled from the model valve: the creep by its force rate
// (firmware/control/smc_creep_schedule.hpp) and the reaching bandwidth by its conductance
// (smc_schedule.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_creep_schedule.hpp"
#include "firmware/control/smc_schedule.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

float u_per_n_s(const c::PneumaticAxisModel<float>& m, float y_m) {
  return c::scheduled_gains(c::ScheduleParams<float>{}, m, y_m).u_per_n_s;
}

TEST(ProductSmcCreepSchedule, OneOnTheNominalAxisLargerForASmallValve) {
  const c::CreepScheduleParams<float> p;
  const c::PneumaticAxisModel<float> nominal;
  // The reference is the nominal model at mid-stroke.
  EXPECT_NEAR(c::creep_gain(p, u_per_n_s(nominal, nominal.stroke_m / 2)), 1.0f, 0.01f);
  // A valve of a tenth the conductance builds a tenth the force rate: ten times the creep.
  c::PneumaticAxisModel<float> small = nominal;
  small.valve_conductance_m3_per_s_pa /= 10;
  EXPECT_NEAR(c::creep_gain(p, u_per_n_s(small, small.stroke_m / 2)), 10.0f, 0.1f);
  // A larger valve keeps the creep; the scale is bounded; off or no model: 1.
  c::PneumaticAxisModel<float> large = nominal;
  large.valve_conductance_m3_per_s_pa *= 4;
  EXPECT_EQ(c::creep_gain(p, u_per_n_s(large, large.stroke_m / 2)), 1.0f);
  small.valve_conductance_m3_per_s_pa /= 100;
  EXPECT_EQ(c::creep_gain(p, u_per_n_s(small, small.stroke_m / 2)), p.max_gain);
  c::CreepScheduleParams<float> off;
  off.enabled = false;
  EXPECT_EQ(c::creep_gain(off, u_per_n_s(small, small.stroke_m / 2)), 1.0f);
  EXPECT_EQ(c::creep_gain(p, 0.0f), 1.0f);
  // The on/off valves' modulator (the unit sets pulsed_actuator): 1.
  c::CreepScheduleParams<float> pulsed;
  pulsed.pulsed_actuator = true;
  EXPECT_EQ(c::creep_gain(pulsed, u_per_n_s(small, small.stroke_m / 2)), 1.0f);
}

// The command after resting 0.5 mm short of the target for 0.4 s after the profile.
float command_after_rest(bool scheduled, float conductance_scale) {
  c::ProductSmc<float> law;
  law.params().creep_schedule.enabled = scheduled;
  law.params().model.valve_conductance_m3_per_s_pa *= conductance_scale;
  ControlInput<float> in;
  in.y_m = 0.1f;
  in.y_d_m = 0.1005f;
  in.e_m = in.y_d_m - in.y_m;
  in.dt_s = 0.002f;
  float u = 0;
  for (int i = 0; i < 200; ++i) u = law.update(in);
  return u;
}

TEST(ProductSmc, CreepOfASmallValveBuildsTheNominalForceRate) {
  // On the nominal valve at mid-stroke the schedule changes nothing (its scale is 1).
  EXPECT_NEAR(command_after_rest(true, 1.0f), command_after_rest(false, 1.0f), 1e-5f);
  // On a valve of a fifth the conductance the creep beyond the overlap is five times
  // larger (0.4 s at 0.05/s: 0.02 unscheduled, 0.1 scheduled).
  const float overlap_u = 2 * c::PneumaticAxisModel<float>{}.valve_overlap;
  const float plain = command_after_rest(false, 0.2f) - overlap_u;
  const float scheduled = command_after_rest(true, 0.2f) - overlap_u;
  EXPECT_GT(plain, 0.0f);
  EXPECT_GT(scheduled, plain + 4 * 0.015f);
}

// The speed loop's term of the law while the demand runs away from a resting piston.
float reaching_term(float valve_scale, bool bounded) {
  c::ProductSmc<float> law;
  law.params().model.valve_conductance_m3_per_s_pa *= valve_scale;
  if (!bounded) law.params().reaching_bandwidth_conductance = 0.0f;
  ControlInput<float> in;
  in.y_m = 0.1f;
  in.y_d_m = 0.1f;
  in.y_d_dot_m_s = 0.05f;
  in.dt_s = 0.002f;
  law.update(in);
  return law.signals().u_smc;
}

TEST(ProductSmc, TheDefaultLowersTheReachingGainForALargerModelValveOnly) {
  // The nominal valve and a smaller one keep the gain; a model valve of twice the
  // conductance gets half the bandwidth by default.
  EXPECT_FLOAT_EQ(reaching_term(1.0f, true), reaching_term(1.0f, false));
  EXPECT_FLOAT_EQ(reaching_term(0.5f, true), reaching_term(0.5f, false));
  EXPECT_NEAR(reaching_term(2.0f, true), 0.5f * reaching_term(2.0f, false),
              1e-3f * std::fabs(reaching_term(2.0f, false)));
  EXPECT_NE(reaching_term(2.0f, false), 0.0f);
}

}  // namespace

namespace {

TEST(ProductSmcSchedule, ReachingBandwidthIsLoweredForALargerValveOnly) {
  // k_s w_n <= 300 rad/s; a valve of twice the reference conductance: <= 150 rad/s.
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(8.0f, 100.0f, 300.0f, 0.0f, 5.7e-8f), 3.0f);
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(8.0f, 100.0f, 300.0f, 2.83e-8f, 2.83e-8f), 3.0f);
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(8.0f, 100.0f, 300.0f, 2.83e-8f, 1.4e-8f), 3.0f);
  EXPECT_NEAR(c::bounded_reaching_gain(8.0f, 100.0f, 300.0f, 2.83e-8f, 5.66e-8f), 1.5f, 1e-4f);
  // Below the bound the gain is the law's own; no bandwidth: no bound.
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(2.0f, 100.0f, 300.0f, 2.83e-8f, 5.66e-8f), 1.5f);
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(1.0f, 100.0f, 300.0f, 2.83e-8f, 5.66e-8f), 1.0f);
  EXPECT_FLOAT_EQ(c::bounded_reaching_gain(8.0f, 100.0f, 0.0f, 2.83e-8f, 5.66e-8f), 8.0f);
}

}  // namespace
