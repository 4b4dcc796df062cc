// The end-game's fast force build while stuck (firmware/control/smc_stuck_build.hpp): up to
// the margin below the model's static friction, from the pressure force with pressure
// sensors, from the command and the model's force rate without; cut at the breakaway.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_stuck_build.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

constexpr float kDt = 0.002f;
constexpr float kRest = 0.002f;   // rest speed, m/s
constexpr float kCount = 10e-6f;  // the encoder's count, m
constexpr float kRate = 2000.0f;  // the model's force rate per unit command, N/s

c::PneumaticAxisModel<float> high_friction_model() {
  c::PneumaticAxisModel<float> m;
  m.friction_n = 44;
  m.static_friction_n = 61;
  return m;
}

c::StuckBuildParams<float> on() {
  c::StuckBuildParams<float> p;
  p.enabled = true;
  // Half the Coulomb friction at rest: something to build after a slide towards the target
  // too (the default, 1, leaves none on this axis: 44 N above 0.7 * 61 N).
  p.rest_force_fraction = 0.5f;
  return p;
}

// Chamber pressures (B at 3 bar absolute) that give the pressure force f_n on the model.
void pressures_for(const c::PneumaticAxisModel<float>& m, float f_n, float& pa, float& pb) {
  const c::PistonAreas<float> a = c::piston_areas(m);
  pb = 3e5f;
  pa = (f_n + pb * a.b_m2 + m.atmospheric_pa * (a.a_m2 - a.b_m2)) / a.a_m2;
}

// The axis model's static friction is a parameter row saved and restored with the set.
TEST(ProductSmcStuckBuild, TheStaticFrictionIsSavedWithTheParameterSet) {
  namespace unit = servopneu::fw::unit;
  unit::UnitParameters<float> p{};
  EXPECT_EQ(p.axis_model.model.static_friction_n, 25.0f);  // the dsnu25's nominal
  p.axis_model.model.static_friction_n = 57.0f;
  std::uint8_t blob[unit::kParameterBlobSize<float>];
  const std::size_t size = unit::serialize_parameters(p, blob, sizeof blob);
  ASSERT_GT(size, 0u);
  unit::UnitParameters<float> loaded{};
  ASSERT_EQ(unit::deserialize_parameters(blob, size, loaded), unit::BlobStatus::ok);
  EXPECT_EQ(loaded.axis_model.model.static_friction_n, 57.0f);
  c::PneumaticAxisModel<float> m;
  m.static_friction_n = -1;
  EXPECT_FALSE(c::valid(m));
}

TEST(ProductSmcStuckBuild, PressureForceIsTheModelsPistonForce) {
  const auto m = high_friction_model();
  float pa = 0, pb = 0;
  pressures_for(m, 25.0f, pa, pb);
  EXPECT_NEAR(c::pressure_force_n(m, pa, pb), 25.0f, 0.01f);
}

// With pressure sensors: the command builds the force towards the target at rate_per_s
// static frictions per second, after rest_time, and stops at margin times the static
// friction of the pressure force plus load.
TEST(ProductSmcStuckBuild, WithPressuresBuildsFastUpToTheMarginOfTheStaticFriction) {
  const auto m = high_friction_model();
  const auto p = on();
  c::StuckBuild<float> b;
  float pa = 0, pb = 0;
  float force_n = 25.0f;  // the profile left this force, the target 0.5 mm ahead (+x)
  int build_ticks = 0;
  for (int i = 0; i < 500; ++i) {
    pressures_for(m, force_n, pa, pb);
    b.update(p, true, m, 0.5e-3f, 0.0f, kRest, kCount, kRate, true, pa, pb, 0.0f, kDt);
    const float u = b.command();
    EXPECT_GE(u, 0.0f);
    if (i * kDt < p.rest_time_s - kDt) {
      EXPECT_EQ(u, 0.0f) << i;
    }
    if (u > 0) {
      ++build_ticks;
      EXPECT_NEAR(u, p.rate_per_s * m.static_friction_n / kRate, 1e-5f);
    }
    force_n += u * kRate * kDt;  // the chambers follow the command
  }
  // It stopped at the margin (the pressure filter's lag adds a few ticks' build).
  EXPECT_GT(build_ticks, 10);
  EXPECT_GE(force_n, p.margin * m.static_friction_n);
  EXPECT_LT(force_n, p.margin * m.static_friction_n + 4.0f);
  EXPECT_EQ(b.command(), 0.0f);

  // A declared load that pushes towards the target counts as built force: less to build.
  c::StuckBuild<float> loaded;
  pressures_for(m, 25.0f, pa, pb);
  for (int i = 0; i < 50; ++i)
    loaded.update(p, true, m, 0.5e-3f, 0.0f, kRest, kCount, kRate, true, pa, pb, 20.0f, kDt);
  EXPECT_EQ(loaded.command(), 0.0f);  // 25 + 20 N is beyond 0.7 * 61 N
}

// Without pressure sensors: from rest_force_fraction of the Coulomb friction in the
// direction the piston last moved, the build adds at the model's force rate.
TEST(ProductSmcStuckBuild, WithoutPressuresBuildsTheMissingForceAtTheModelsRate) {
  const auto m = high_friction_model();
  const auto p = on();
  for (const float last_speed : {1e-2f, -1e-2f}) {
    c::StuckBuild<float> b;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    // The piston slid (in the direction last_speed) and stopped 0.5 mm short (+x).
    b.update(p, true, m, 0.5e-3f, last_speed, kRest, kCount, kRate, false, nan, nan, 0.0f, kDt);
    float built_n = 0;
    for (int i = 0; i < 500; ++i) {
      b.update(p, true, m, 0.5e-3f, 0.0f, kRest, kCount, kRate, false, nan, nan, 0.0f, kDt);
      EXPECT_TRUE(std::isfinite(b.command()));
      built_n += b.command() * kRate * kDt;
    }
    const float rest_n = (last_speed > 0 ? 1.0f : -1.0f) * p.rest_force_fraction * m.friction_n;
    EXPECT_NEAR(built_n, p.margin * m.static_friction_n - rest_n, 1.0f) << last_speed;
  }
}

// Cut at the breakaway; a count's drift in the presliding pauses it and keeps what it built.
TEST(ProductSmcStuckBuild, CutAtTheBreakawayPausedByACountsDrift) {
  const auto m = high_friction_model();
  auto p = on();
  p.progress_m = 0;  // by the speed alone (the progress would pause it too)
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c::StuckBuild<float> b;
  float e_m = 0.5e-3f;
  const auto tick = [&](float v) {
    b.update(p, true, m, e_m, v, kRest, kCount, kRate, false, nan, nan, 0.0f, kDt);
    return b.command();
  };
  for (int i = 0; i < 20; ++i) tick(0.0f);
  EXPECT_GT(tick(0.0f), 0.0f);
  // One count towards the target with the speed estimate's step: no build while it moves.
  e_m -= kCount;
  EXPECT_EQ(tick(5e-3f), 0.0f);
  // At rest again: the build goes on after rest_time, with what it had built kept.
  for (int i = 0; i < 16; ++i) tick(0.0f);
  EXPECT_GT(tick(0.0f), 0.0f);
  // It breaks away: sliding beyond breakaway_counts, the build is cut for good this rest.
  for (int i = 0; i < 10; ++i) {
    e_m -= 2 * kCount;
    EXPECT_EQ(tick(10e-3f), 0.0f) << i;
  }
}

// A piston that slides on slowly towards the target (below the rest speed) is not stuck: no
// build while it advances progress_m within rest_time; once it stops advancing, the build.
TEST(ProductSmcStuckBuild, NoBuildWhileItStillCreepsTowardsTheTarget) {
  const auto m = high_friction_model();
  const auto p = on();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c::StuckBuild<float> b;
  float e_m = 0.5e-3f;
  float most = 0;
  // 1 mm/s (half the rest speed): one count every 5 ticks, for 0.4 s.
  for (int i = 0; i < 200; ++i) {
    if (i % 5 == 4) e_m -= kCount;
    b.update(p, true, m, e_m, 1e-3f, kRest, kCount, kRate, false, nan, nan, 0.0f, kDt);
    most = std::fmax(most, std::fabs(b.command()));
  }
  EXPECT_EQ(most, 0.0f);
  // It stops: after rest_time the build starts.
  for (int i = 0; i < 20; ++i)
    b.update(p, true, m, e_m, 0.0f, kRest, kCount, kRate, false, nan, nan, 0.0f, kDt);
  EXPECT_GT(b.command(), 0.0f);
}

TEST(ProductSmcStuckBuild, OffInactiveOrWithoutStaticFrictionNothing) {
  auto m = high_friction_model();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto run = [&](const c::StuckBuildParams<float>& p, bool active,
                       const c::PneumaticAxisModel<float>& model, float e_m, float rate) {
    c::StuckBuild<float> b;
    float most = 0;
    for (int i = 0; i < 200; ++i) {
      b.update(p, active, model, e_m, 0.0f, kRest, kCount, rate, false, nan, nan, 0.0f, kDt);
      EXPECT_TRUE(std::isfinite(b.command()));
      most = std::fmax(most, std::fabs(b.command()));
    }
    return most;
  };
  EXPECT_GT(run(on(), true, m, 0.5e-3f, kRate), 0.0f);
  auto off = on();
  off.enabled = false;
  EXPECT_EQ(run(off, true, m, 0.5e-3f, kRate), 0.0f);
  EXPECT_EQ(run(on(), false, m, 0.5e-3f, kRate), 0.0f);
  EXPECT_EQ(run(on(), true, m, nan, kRate), 0.0f);
  EXPECT_EQ(run(on(), true, m, 0.5e-3f, nan), 0.0f);
  EXPECT_EQ(run(on(), true, m, 15e-6f, kRate), 0.0f);  // within min_error: the creep's
  EXPECT_GT(run(on(), true, m, -25e-6f, kRate), 0.0f);
  m.static_friction_n = 0;  // unknown
  EXPECT_EQ(run(on(), true, m, 0.5e-3f, kRate), 0.0f);
  // The command is bounded by max_command.
  auto fast = on();
  fast.rate_per_s = 1e3f;
  EXPECT_FLOAT_EQ(run(fast, true, high_friction_model(), 0.5e-3f, kRate), fast.max_command);
  // Invalid rows are refused.
  auto bad = on();
  bad.margin = 1.5f;
  EXPECT_FALSE(c::valid(bad));
  EXPECT_TRUE(c::valid(on()));
}

// In the law: resting 0.5 mm short after the profile with the pressures of 25 N, the
// command is larger with the part on (the build on top of the creep), and NaN pressures
// give a finite command.
TEST(ProductSmcStuckBuild, InTheLawTheBuildAddsToTheCreep) {
  const auto command_after = [](bool enabled, float pa, float pb) {
    c::ProductSmc<float> law;
    law.params().model = high_friction_model();
    law.params().stuck_build.enabled = enabled;
    ControlInput<float> in;
    in.y_m = 0.1f;
    in.y_d_m = 0.1005f;
    in.e_m = in.y_d_m - in.y_m;
    in.dt_s = kDt;
    in.has_pressures = true;
    in.pa_pa = pa;
    in.pb_pa = pb;
    float u = 0;
    for (int i = 0; i < 30; ++i) u = law.update(in);
    return u;
  };
  float pa = 0, pb = 0;
  pressures_for(high_friction_model(), 25.0f, pa, pb);
  EXPECT_GT(command_after(true, pa, pb), command_after(false, pa, pb) + 0.005f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(std::isfinite(command_after(true, nan, nan)));
}

}  // namespace
