// The sliding mode family, piece by piece, at and around every threshold of
// docs/control.md (the thesis's laws), and the composition of the presets.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/sliding_mode.hpp"
#include "firmware/control/smc_accel_correction.hpp"
#include "firmware/control/smc_presets.hpp"
#include "firmware/control/smc_pulse_number.hpp"
#include "firmware/control/smc_reaching.hpp"
#include "firmware/control/smc_surface.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

namespace {

float above(float x) {
  return std::nextafter(x, std::numeric_limits<float>::infinity());
}
float below(float x) {
  return std::nextafter(x, -std::numeric_limits<float>::infinity());
}

// ---------------------------------------------------------------- surface
TEST(ControlSmcSurface, OneLine) {
  c::SurfaceParams<float> p;
  p.kind = c::SurfaceKind::one_line;
  p.lambda_s = 0.03f;
  EXPECT_FLOAT_EQ(c::surface(p, 0.01f, -0.5f), 0.01f - 0.03f * 0.5f);
  EXPECT_FLOAT_EQ(c::surface(p, -0.01f, 0.5f), -(0.01f - 0.03f * 0.5f));
  EXPECT_EQ(c::surface(p, 0.0f, 0.0f), 0.0f);
}

TEST(ControlSmcSurface, TwoLinesSwitchAtEkOnMagnitude) {
  c::SurfaceParams<float> p;
  p.kind = c::SurfaceKind::two_lines;
  p.lambda1_near_s = 0.05f;
  p.lambda2_far_s = 0.02f;
  p.e_k_m = 0.002f;
  const float ed = -0.1f;
  // |e| <= e_k: near line (lambda1), exactly at e_k included.
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, 0.002f), 0.05f);
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, -0.002f), 0.05f);
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, below(0.002f)), 0.05f);
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, 0.0f), 0.05f);
  // |e| > e_k: far line (lambda2), symmetric in the sign of e.
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, above(0.002f)), 0.02f);
  EXPECT_FLOAT_EQ(c::surface_lambda_s(p, -above(0.002f)), 0.02f);
  EXPECT_FLOAT_EQ(c::surface(p, 0.002f, ed), 0.002f + 0.05f * ed);
  EXPECT_FLOAT_EQ(c::surface(p, 0.01f, ed), 0.01f + 0.02f * ed);
  EXPECT_FLOAT_EQ(c::surface(p, -0.01f, -ed), -(0.01f + 0.02f * ed));
}

TEST(ControlSmcSurface, Validation) {
  c::SurfaceParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.lambda2_far_s = 0.0f;
  EXPECT_FALSE(c::valid(p));
  p.kind = c::SurfaceKind::one_line;  // lambda2 unused by one line
  EXPECT_TRUE(c::valid(p));
  p.lambda_s = -1.0f;
  EXPECT_FALSE(c::valid(p));
  p.lambda_s = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(c::valid(p));
  c::SurfaceParams<float> q;
  q.e_k_m = -0.001f;
  EXPECT_FALSE(c::valid(q));
}

// ---------------------------------------------------------------- reaching laws
TEST(ControlSmcReaching, SwitchingWithSignZero) {
  c::ReachingParams<float> p;
  p.kind = c::ReachingKind::switching;
  p.u_max = 0.8f;
  EXPECT_EQ(c::reaching_law(p, 0.0f), 0.0f);
  EXPECT_EQ(c::reaching_law(p, 1e-30f), 0.8f);
  EXPECT_EQ(c::reaching_law(p, -1e-30f), -0.8f);
  EXPECT_EQ(c::reaching_law(p, 5.0f), 0.8f);
  EXPECT_FLOAT_EQ(c::boundary_layer_width_m(p), 0.0f);
  EXPECT_FALSE(c::inside_boundary_layer(p, 0.0f));
}

TEST(ControlSmcReaching, BoundaryLayerAtAndAroundSk) {
  c::ReachingParams<float> p;
  p.kind = c::ReachingKind::boundary_layer;
  p.u_max = 1.0f;
  p.s_k_m = 0.01f;
  EXPECT_EQ(c::reaching_law(p, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.005f), 0.5f);
  EXPECT_FLOAT_EQ(c::reaching_law(p, -0.0025f), -0.25f);
  EXPECT_EQ(c::reaching_law(p, 0.01f), 1.0f);    // s >= s_k
  EXPECT_EQ(c::reaching_law(p, -0.01f), -1.0f);  // s <= -s_k
  EXPECT_NEAR(c::reaching_law(p, below(0.01f)), 1.0f, 1e-6f);
  EXPECT_LT(c::reaching_law(p, below(0.01f)), 1.0f);
  EXPECT_EQ(c::reaching_law(p, above(0.01f)), 1.0f);
  EXPECT_TRUE(c::inside_boundary_layer(p, below(0.01f)));
  EXPECT_FALSE(c::inside_boundary_layer(p, 0.01f));
  EXPECT_FALSE(c::inside_boundary_layer(p, -0.01f));
}

TEST(ControlSmcReaching, ModifiedBoundaryLayerThresholdU0) {
  c::ReachingParams<float> p;
  p.kind = c::ReachingKind::modified_boundary_layer;
  p.u_max = 1.0f;
  p.u0 = 0.2f;
  p.s_k_m = 0.01f;
  EXPECT_EQ(c::reaching_law(p, 0.0f), 0.0f);  // sign(0) = 0
  // Just off zero the command jumps to u0: the threshold against stick-slip.
  EXPECT_NEAR(c::reaching_law(p, 1e-7f), 0.2f, 1e-5f);
  EXPECT_NEAR(c::reaching_law(p, -1e-7f), -0.2f, 1e-5f);
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.005f), 0.2f + 0.8f * 0.5f);
  EXPECT_FLOAT_EQ(c::reaching_law(p, -0.005f), -(0.2f + 0.8f * 0.5f));
  EXPECT_EQ(c::reaching_law(p, 0.01f), 1.0f);
  EXPECT_EQ(c::reaching_law(p, -0.01f), -1.0f);
  EXPECT_NEAR(c::reaching_law(p, below(0.01f)), 1.0f, 1e-6f);
  EXPECT_LT(c::reaching_law(p, below(0.01f)), 1.0f);
}

TEST(ControlSmcReaching, DoubleModifiedAtSk1AndSk2) {
  c::ReachingParams<float> p;
  p.kind = c::ReachingKind::double_modified_boundary_layer;
  p.u_max = 1.0f;
  p.u0 = 0.2f;
  p.s_k1_m = 0.002f;
  p.s_k2_m = 0.01f;
  p.delta = 0.5f;
  const auto outer = [&](float s) { return 0.2f * c::sign(s) + 0.8f * s / 0.01f; };
  EXPECT_EQ(c::reaching_law(p, 0.0f), 0.0f);
  // Inner layer |s| < s_k1: delta times the outer line.
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.001f), 0.5f * outer(0.001f));
  EXPECT_FLOAT_EQ(c::reaching_law(p, below(0.002f)), 0.5f * outer(below(0.002f)));
  EXPECT_FLOAT_EQ(c::reaching_law(p, -below(0.002f)), -0.5f * outer(below(0.002f)));
  // |s| == s_k1 belongs to the outer step.
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.002f), outer(0.002f));
  EXPECT_FLOAT_EQ(c::reaching_law(p, -0.002f), outer(-0.002f));
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.006f), outer(0.006f));
  EXPECT_LT(c::reaching_law(p, below(0.01f)), 1.0f);
  // |s| >= s_k2: full drive.
  EXPECT_EQ(c::reaching_law(p, 0.01f), 1.0f);
  EXPECT_EQ(c::reaching_law(p, -0.01f), -1.0f);
  EXPECT_EQ(c::reaching_law(p, 0.5f), 1.0f);
  EXPECT_FLOAT_EQ(c::boundary_layer_width_m(p), 0.01f);
  // delta = 1 makes the two steps one modified layer of width s_k2.
  p.delta = 1.0f;
  EXPECT_FLOAT_EQ(c::reaching_law(p, 0.001f), outer(0.001f));
}

TEST(ControlSmcReaching, Validation) {
  c::ReachingParams<float> p;
  EXPECT_TRUE(c::valid(p));
  p.s_k1_m = p.s_k2_m;  // s_k1 < s_k2 required
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.delta = 0.0f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.delta = 1.0f;
  EXPECT_TRUE(c::valid(p));
  p.u0 = p.u_max;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.u_max = 1.5f;
  EXPECT_FALSE(c::valid(p));
  p = {};
  p.kind = c::ReachingKind::boundary_layer;
  p.s_k_m = 0.0f;
  EXPECT_FALSE(c::valid(p));
}

// ---------------------------------------------------------------- acceleration correction
TEST(ControlSmcAccel, TruthTable) {
  c::AccelCorrectionParams<float> p;
  p.enabled = true;
  p.s_a_m = 0.001f;
  const float ub = 0.7f;
  const float in = 0.0005f;
  // At rest: the literal table does not look at the speed (its u = 0 regions hold there).
  constexpr float kAtRest = 0.0f;
  // Outside the layer (|s| >= s_a) u_ba = u_b whatever e'' is.
  for (float edd : {-1.0f, 0.0f, 1.0f}) {
    EXPECT_EQ(c::accel_correct(p, 0.001f, edd, ub, kAtRest), ub);
    EXPECT_EQ(c::accel_correct(p, -0.001f, edd, -ub, kAtRest), -ub);
    EXPECT_EQ(c::accel_correct(p, above(0.001f), edd, ub, kAtRest), ub);
    EXPECT_EQ(c::accel_correct(p, -above(0.001f), edd, -ub, kAtRest), -ub);
  }
  // 0 < s < s_a
  EXPECT_EQ(c::accel_correct(p, in, -1.0f, ub, kAtRest), ub);
  EXPECT_EQ(c::accel_correct(p, in, 0.0f, ub, kAtRest), ub);  // e'' <= 0 includes 0
  EXPECT_EQ(c::accel_correct(p, in, 1e-6f, ub, kAtRest), 0.0f);
  EXPECT_EQ(c::accel_correct(p, below(0.001f), 1.0f, ub, kAtRest), 0.0f);
  EXPECT_EQ(c::accel_correct(p, below(0.001f), -1.0f, ub, kAtRest), ub);
  // s == 0
  EXPECT_EQ(c::accel_correct(p, 0.0f, -1.0f, ub, kAtRest), 0.0f);
  EXPECT_EQ(c::accel_correct(p, 0.0f, 1.0f, ub, kAtRest), 0.0f);
  // -s_a < s < 0
  EXPECT_EQ(c::accel_correct(p, -in, -1.0f, -ub, kAtRest), 0.0f);
  EXPECT_EQ(c::accel_correct(p, -in, 0.0f, -ub, kAtRest), 0.0f);
  EXPECT_EQ(c::accel_correct(p, -in, 1e-6f, -ub, kAtRest), -ub);
  EXPECT_EQ(c::accel_correct(p, -below(0.001f), 1.0f, -ub, kAtRest), -ub);
  EXPECT_EQ(c::accel_correct(p, -below(0.001f), -1.0f, -ub, kAtRest), 0.0f);
  // Disabled: transparent.
  p.enabled = false;
  EXPECT_EQ(c::accel_correct(p, in, 1.0f, ub, kAtRest), ub);
  EXPECT_EQ(c::accel_correct(p, 0.0f, 1.0f, ub, kAtRest), ub);
}

// The release_at_rest variant: the table's u = 0 regions only while the piston moves.
TEST(ControlSmcAccel, ReleaseAtRestKeepsTheCommandOnlyAtRest) {
  c::AccelCorrectionParams<float> p;
  p.enabled = true;
  p.s_a_m = 0.001f;
  p.variant = c::AccelCorrectionVariant::release_at_rest;
  p.rest_speed_m_s = 0.0005f;
  const float ub = 0.7f, in = 0.0005f;
  // At rest (and just below the rest speed, either way): u_b in every region of the layer,
  // the ones where the literal table gives 0 included (the piston parked after an overshoot:
  // -s_a < s < 0, e'' = 0).
  for (float v : {0.0f, 0.0004f, -0.0004f}) {
    EXPECT_EQ(c::accel_correct(p, -in, 0.0f, -ub, v), -ub) << v;
    EXPECT_EQ(c::accel_correct(p, -in, -1.0f, -ub, v), -ub) << v;
    EXPECT_EQ(c::accel_correct(p, in, 1.0f, ub, v), ub) << v;
    EXPECT_EQ(c::accel_correct(p, 0.0f, 0.0f, ub, v), ub) << v;
  }
  // Moving (at or above the rest speed, either way): the literal table.
  c::AccelCorrectionParams<float> literal = p;
  literal.variant = c::AccelCorrectionVariant::literal;
  for (float v : {0.0005f, -0.0005f, 0.01f, -0.2f})
    for (float s : {-0.002f, -in, 0.0f, in, 0.002f})
      for (float edd : {-1.0f, 0.0f, 1.0f})
        EXPECT_EQ(c::accel_correct(p, s, edd, ub, v), c::accel_correct(literal, s, edd, ub, v))
            << "v " << v << " s " << s << " e'' " << edd;
  // Its rest speed must be positive.
  EXPECT_TRUE(c::valid(p));
  p.rest_speed_m_s = 0.0f;
  EXPECT_FALSE(c::valid(p));
  p.rest_speed_m_s = 0.0005f;
  p.variant = static_cast<c::AccelCorrectionVariant>(2);
  EXPECT_FALSE(c::valid(p));
}

// ---------------------------------------------------------------- pulse-number modification
c::PulseNumberParams<float> pnm_table() {
  c::PulseNumberParams<float> p;
  p.enabled = true;
  p.points = 3;
  p.abs_e_m = {0.001f, 0.01f, 0.05f};
  p.n = {12, 8, 4};
  return p;
}

TEST(ControlSmcPulse, TableInterpolationAndClamping) {
  const auto p = pnm_table();
  EXPECT_EQ(c::pulse_number(p, 0.0f), 12);    // below the first point: held
  EXPECT_EQ(c::pulse_number(p, 0.001f), 12);  // at a breakpoint
  EXPECT_EQ(c::pulse_number(p, 0.01f), 8);
  EXPECT_EQ(c::pulse_number(p, 0.05f), 4);
  EXPECT_EQ(c::pulse_number(p, 1.0f), 4);      // beyond the last point: held
  EXPECT_EQ(c::pulse_number(p, 0.0055f), 10);  // midpoint 0.001..0.01: exactly 10
  EXPECT_EQ(c::pulse_number(p, 0.03f), 6);     // midpoint 0.01..0.05: exactly 6
  // Rounding to the nearest integer: 0.01 + 0.25*0.04 -> 7.0; just either side of 7.5.
  EXPECT_EQ(c::pulse_number(p, 0.02f), 7);
  EXPECT_EQ(c::pulse_number(p, 0.0149f), 8);  // n = 7.51 -> 8
  EXPECT_EQ(c::pulse_number(p, 0.0151f), 7);  // n = 7.49 -> 7
  EXPECT_EQ(c::pulse_number(p, std::numeric_limits<float>::quiet_NaN()), 12);
  c::PulseNumberParams<float> one = p;
  one.points = 1;
  EXPECT_EQ(c::pulse_number(one, 0.3f), 12);
}

TEST(ControlSmcPulse, Validation) {
  auto p = pnm_table();
  EXPECT_TRUE(c::valid(p));
  p.n[1] = 1;  // n >= 2
  EXPECT_FALSE(c::valid(p));
  p = pnm_table();
  p.abs_e_m[2] = p.abs_e_m[1];  // strictly increasing
  EXPECT_FALSE(c::valid(p));
  p = pnm_table();
  p.points = 0;
  EXPECT_FALSE(c::valid(p));
  p.points = c::kPulseTableMaxPoints + 1;
  EXPECT_FALSE(c::valid(p));
  p = pnm_table();
  p.amplitude_kind = c::PulseAmplitude::fixed;
  p.amplitude = 0.0f;
  EXPECT_FALSE(c::valid(p));
  p.enabled = false;  // a disabled modification is never refused
  EXPECT_TRUE(c::valid(p));
}

// Where the pulses act: outside the reaching law's layer (the thesis's region), or, in the
// outside_s_p variant, wherever |s| >= s_p whatever the layer.
TEST(ControlSmcPulse, RegionOutsideTheLayerOrFromSp) {
  auto p = pnm_table();
  EXPECT_TRUE(c::in_pulse_region(p, 0.5f, false));
  EXPECT_FALSE(c::in_pulse_region(p, 0.5f, true));  // inside the layer: never, whatever s
  p.region = c::PulseRegion::outside_s_p;
  p.s_p_m = 0.01f;
  EXPECT_TRUE(c::in_pulse_region(p, 0.01f, true));
  EXPECT_TRUE(c::in_pulse_region(p, -0.02f, true));
  EXPECT_FALSE(c::in_pulse_region(p, 0.0099f, false));
  EXPECT_FALSE(c::in_pulse_region(p, -0.0099f, true));
  EXPECT_TRUE(c::valid(p));
  p.s_p_m = 0.0f;
  EXPECT_FALSE(c::valid(p));
  p.s_p_m = 0.01f;
  p.region = static_cast<c::PulseRegion>(2);
  EXPECT_FALSE(c::valid(p));
}

TEST(ControlSmcPulse, FirstSampleOfEveryPeriodReversed) {
  auto p = pnm_table();
  c::PulseNumberModulator<float> m;
  const float e = 0.05f;  // n = 4
  // Period boundaries: samples 0, 4, 8, 12 are reversed, all others pass.
  for (int k = 0; k < 16; ++k) {
    const float u = m.apply(p, 0.9f, e, true);
    if (k % 4 == 0) {
      EXPECT_FLOAT_EQ(u, -0.9f) << k;
      EXPECT_TRUE(m.pulse_active()) << k;
    } else {
      EXPECT_FLOAT_EQ(u, 0.9f) << k;
      EXPECT_FALSE(m.pulse_active()) << k;
    }
    EXPECT_EQ(m.period_samples(), 4);
  }
  // Negative command: reversed to positive, same magnitude.
  m.reset();
  EXPECT_FLOAT_EQ(m.apply(p, -0.6f, e, true), 0.6f);
  EXPECT_FLOAT_EQ(m.apply(p, -0.6f, e, true), -0.6f);
}

TEST(ControlSmcPulse, PeriodLengthHeldUntilNextPeriodStart) {
  auto p = pnm_table();
  c::PulseNumberModulator<float> m;
  // Start with n = 4, switch the error to n = 12 in the middle of the period.
  EXPECT_LT(m.apply(p, 1.0f, 0.05f, true), 0.0f);
  EXPECT_GT(m.apply(p, 1.0f, 0.0f, true), 0.0f);
  EXPECT_GT(m.apply(p, 1.0f, 0.0f, true), 0.0f);
  EXPECT_GT(m.apply(p, 1.0f, 0.0f, true), 0.0f);
  EXPECT_LT(m.apply(p, 1.0f, 0.0f, true), 0.0f);  // sample 4: new period, now n = 12
  EXPECT_EQ(m.period_samples(), 12);
  for (int k = 1; k < 12; ++k) EXPECT_GT(m.apply(p, 1.0f, 0.0f, true), 0.0f) << k;
  EXPECT_LT(m.apply(p, 1.0f, 0.0f, true), 0.0f);
}

TEST(ControlSmcPulse, OnlyOutsideBoundaryLayerAndRestartsOnLeaving) {
  auto p = pnm_table();
  c::PulseNumberModulator<float> m;
  EXPECT_LT(m.apply(p, 1.0f, 0.05f, true), 0.0f);
  EXPECT_GT(m.apply(p, 1.0f, 0.05f, true), 0.0f);
  // Inside the layer: never reversed.
  for (int k = 0; k < 10; ++k) EXPECT_FLOAT_EQ(m.apply(p, 0.3f, 0.05f, false), 0.3f);
  // Leaving the layer starts a new period with a reversed sample.
  EXPECT_LT(m.apply(p, 1.0f, 0.05f, true), 0.0f);
}

TEST(ControlSmcPulse, FixedAmplitude) {
  auto p = pnm_table();
  p.amplitude_kind = c::PulseAmplitude::fixed;
  p.amplitude = 0.25f;
  c::PulseNumberModulator<float> m;
  EXPECT_FLOAT_EQ(m.apply(p, 1.0f, 0.05f, true), -0.25f);
  EXPECT_FLOAT_EQ(m.apply(p, 1.0f, 0.05f, true), 1.0f);
}

// ---------------------------------------------------------------- composed controller
ControlInput<float> input(float e, float ed, float edd = 0.0f) {
  ControlInput<float> in;
  in.e_m = e;
  in.e_dot_m_s = ed;
  in.e_ddot_m_s2 = edd;
  return in;
}

TEST(ControlSmcController, ClassicalPresetChattersWithFullCommand) {
  c::SlidingModeController<float> smc(c::smc_preset<float>(c::SmcConfig::classical));
  const float um = smc.params().reaching.u_max;
  EXPECT_EQ(smc.update(input(0.001f, 0.0f)), um);
  EXPECT_EQ(smc.update(input(-0.001f, 0.0f)), -um);
  EXPECT_EQ(smc.update(input(0.0f, 0.0f)), 0.0f);
  // s = e + lambda*e' < 0 although e > 0: braking on the line.
  const float lambda = smc.params().surface.lambda_s;
  EXPECT_EQ(smc.update(input(0.001f, -2.0f * 0.001f / lambda)), -um);
}

TEST(ControlSmcController, PresetsMatchTheFigureTable) {
  using S = c::SurfaceKind;
  using R = c::ReachingKind;
  struct Row {
    c::SmcConfig cfg;
    S s;
    R r;
    bool accel;
    bool pulse;
  };
  const Row rows[] = {
      {c::SmcConfig::classical, S::one_line, R::switching, false, false},
      {c::SmcConfig::fig6_7, S::two_lines, R::switching, false, false},
      {c::SmcConfig::fig9_10, S::two_lines, R::modified_boundary_layer, true, true},
      {c::SmcConfig::fig11, S::one_line, R::boundary_layer, false, false},
      {c::SmcConfig::fig12, S::one_line, R::modified_boundary_layer, false, false},
      {c::SmcConfig::fig13, S::one_line, R::double_modified_boundary_layer, false, false},
      {c::SmcConfig::fig14_15, S::two_lines, R::double_modified_boundary_layer, true, false},
      {c::SmcConfig::fig17_18, S::two_lines, R::double_modified_boundary_layer, true, false},
  };
  for (const Row& row : rows) {
    const auto p = c::smc_preset<float>(row.cfg);
    EXPECT_EQ(p.surface.kind, row.s) << c::smc_config_name(row.cfg);
    EXPECT_EQ(p.reaching.kind, row.r) << c::smc_config_name(row.cfg);
    EXPECT_EQ(p.accel.enabled, row.accel) << c::smc_config_name(row.cfg);
    EXPECT_EQ(p.pulse.enabled, row.pulse) << c::smc_config_name(row.cfg);
    EXPECT_TRUE(c::valid(p)) << c::smc_config_name(row.cfg);
  }
}

TEST(ControlSmcController, Fig910ComposesAllParts) {
  auto p = c::smc_preset<float>(c::SmcConfig::fig9_10);
  p.surface.e_k_m = 0.002f;
  p.surface.lambda2_far_s = 0.02f;
  p.reaching.u_max = 1.0f;
  p.reaching.s_k_m = 0.01f;
  p.reaching.u0 = 0.1f;
  p.accel.s_a_m = 0.001f;
  p.pulse.points = 1;
  p.pulse.abs_e_m = {0.0f};
  p.pulse.n = {3};
  c::SlidingModeController<float> smc(p);
  // Far outside the layer: full drive with one reversed sample every 3.
  EXPECT_FLOAT_EQ(smc.update(input(0.05f, 0.0f)), -1.0f);
  EXPECT_TRUE(smc.signals().pulse);
  EXPECT_FLOAT_EQ(smc.update(input(0.05f, 0.0f)), 1.0f);
  EXPECT_FLOAT_EQ(smc.update(input(0.05f, 0.0f)), 1.0f);
  EXPECT_FLOAT_EQ(smc.update(input(0.05f, 0.0f)), -1.0f);
  // Inside the boundary layer, outside s_a: the modified layer, no pulses.
  const float u = smc.update(input(0.005f, 0.0f));
  EXPECT_FLOAT_EQ(u, 0.1f + 0.9f * 0.005f / 0.01f);
  EXPECT_FALSE(smc.signals().pulse);
  // Inside s_a with e'' > 0 and s > 0: cut to zero; e'' <= 0 keeps it.
  EXPECT_EQ(smc.update(input(0.0005f, 0.0f, 1.0f)), 0.0f);
  EXPECT_FLOAT_EQ(smc.update(input(0.0005f, 0.0f, -1.0f)), 0.1f + 0.9f * 0.0005f / 0.01f);
  EXPECT_TRUE(smc.signals().in_boundary_layer);
}

TEST(ControlSmcController, ResetRestartsPulsePeriod) {
  auto p = c::smc_preset<float>(c::SmcConfig::fig9_10);
  p.pulse.points = 1;
  p.pulse.abs_e_m = {0.0f};
  p.pulse.n = {5};
  p.reaching.s_k_m = 0.01f;  // e = 50 mm is outside the layer
  c::SlidingModeController<float> smc(p);
  EXPECT_LT(smc.update(input(0.05f, 0.0f)), 0.0f);
  EXPECT_GT(smc.update(input(0.05f, 0.0f)), 0.0f);
  smc.reset();
  EXPECT_LT(smc.update(input(0.05f, 0.0f)), 0.0f);
}

TEST(ControlSmcController, OutputBoundedAndFiniteForRandomInputs) {
  std::uint32_t state = 12345u;
  const auto rnd = [&state](float scale) {
    state = state * 1664525u + 1013904223u;
    return scale * (static_cast<float>(state >> 8) / 8388608.0f - 1.0f);
  };
  for (std::size_t k = 0; k < c::kSmcConfigCount; ++k) {
    c::SlidingModeController<float> smc(c::smc_preset<float>(static_cast<c::SmcConfig>(k)));
    for (int i = 0; i < 5000; ++i) {
      const float scale = i % 3 == 0 ? 1e6f : (i % 3 == 1 ? 1.0f : 1e-4f);
      const float u = smc.update(input(rnd(scale), rnd(scale), rnd(scale)));
      ASSERT_TRUE(std::isfinite(u));
      ASSERT_LE(std::fabs(u), 1.0f);
      // valve_command() would turn a NaN into 0: the signals behind u must be finite.
      const auto& s = smc.signals();
      ASSERT_TRUE(std::isfinite(s.s_m) && std::isfinite(s.u_b) && std::isfinite(s.u_p) &&
                  std::isfinite(s.u_ba))
          << i;
      ASSERT_LE(std::fabs(s.u_b), smc.params().reaching.u_max) << i;
    }
    // Still pushing towards the target for a steady error of either sign (the pulse
    // number reverses at most every second sample).
    for (const float sign : {1.0f, -1.0f}) {
      SCOPED_TRACE(sign);
      EXPECT_GT(sign * servopneu::test::steady_response(smc, sign * 0.2f), 0.1f);
    }
  }
}

TEST(ControlSmcController, DoublePrecisionInstantiates) {
  c::SlidingModeController<double> smc(c::smc_preset<double>(c::SmcConfig::fig17_18));
  ControlInput<double> in;
  in.e_m = 1.0;  // far outside every layer
  EXPECT_EQ(smc.update(in), smc.params().reaching.u_max);
}

}  // namespace

namespace {

// Standalone use without valid(): a broken table must not crash or stop the pulses.
TEST(ControlSmcPulse, UncheckedTableIsSafe) {
  c::PulseNumberParams<float> p;
  p.enabled = true;
  p.points = 0;
  p.n = {1, 0, 0};
  EXPECT_EQ(c::pulse_period(p, 0.01f), 2);
  p.points = 200;
  p.abs_e_m.fill(0.01f);  // not increasing
  EXPECT_GE(c::pulse_period(p, 0.005f), 2);
  EXPECT_GE(c::pulse_period(p, 0.02f), 2);
  c::PulseNumberModulator<float> m;
  int reversed = 0;
  for (int k = 0; k < 10; ++k) reversed += m.apply(p, 1.0f, 0.02f, true) < 0.0f ? 1 : 0;
  EXPECT_EQ(reversed, 5);  // period clamped to 2
}

}  // namespace
