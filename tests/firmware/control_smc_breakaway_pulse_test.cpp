// The product law's breakaway pulse (smc_breakaway_pulse.hpp), the end-game's hold on
// crossing (smc_endgame.hpp) and the learned gain's upscale bound (smc_speed_gain_learner.hpp).
#include <gtest/gtest.h>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_breakaway_pulse.hpp"
#include "firmware/control/smc_endgame.hpp"
#include "firmware/control/smc_speed_gain_learner.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::reading;

constexpr float kDt = 0.002f;
constexpr float kRest = 0.002f;       // rest speed, m/s
constexpr float kForceRate = 1.0e4f;  // K_q, N/s per unit command beyond the overlap
constexpr float kFriction = 18.0f;    // the model's seal friction, N
constexpr float kError = 0.2e-3f;     // 0.2 mm short: within the pulse's band
constexpr float kLurch = 0.03f;       // a breakaway's speed, m/s

void tick(c::BreakawayPulse<float>& b, const c::BreakawayPulseParams<float>& p, float e_m,
          float v_m_s, bool active = true) {
  b.update(p, active, e_m, v_m_s, kRest, kForceRate, kFriction, kDt);
}

TEST(ProductSmcBreakawayPulse, OneReversePulseSizedByTheForceWhenARestingPistonBreaksAway) {
  c::BreakawayPulseParams<float> p;
  c::BreakawayPulse<float> b;
  tick(b, p, kError, 0.0f);  // at rest near the target: armed
  EXPECT_FALSE(b.pulsing());
  tick(b, p, kError, kLurch);  // breaks away towards the target
  ASSERT_TRUE(b.pulsing());
  EXPECT_FLOAT_EQ(b.command(p), -p.amplitude);
  // 0.3 * 18 N / (1e4 N/s * 0.1) = 5.4 ms: this tick and two more.
  int ticks = 1;
  while (ticks < 100) {
    tick(b, p, kError, kLurch);
    if (!b.pulsing()) break;
    ++ticks;
  }
  EXPECT_EQ(ticks, 3);
  EXPECT_FLOAT_EQ(b.command(p), 0.0f);
  for (int i = 0; i < 20; ++i) tick(b, p, kError, kLurch);  // the same lurch: no second pulse
  EXPECT_FALSE(b.pulsing());
  tick(b, p, -kError, 0.0f);  // at rest past the target, breaks away back towards it
  tick(b, p, -kError, -kLurch);
  EXPECT_FLOAT_EQ(b.command(p), p.amplitude);
}

TEST(ProductSmcBreakawayPulse, NoPulseAwayFromTheTargetBeyondItsBandUnarmedOrOff) {
  c::BreakawayPulseParams<float> p;
  c::BreakawayPulse<float> b;
  tick(b, p, kError, 0.0f);
  tick(b, p, kError, -kLurch);  // away from the target (a count's jitter back)
  EXPECT_FALSE(b.pulsing());
  tick(b, p, kError, 0.0f);
  tick(b, p, kError, 0.5f * p.trigger_speed_m_s);  // pre-sliding creep, slower than a lurch
  EXPECT_FALSE(b.pulsing());
  tick(b, p, 2.0f * p.band_m, 0.0f);
  tick(b, p, 2.0f * p.band_m, kLurch);  // farther off: a lurch there is progress
  EXPECT_FALSE(b.pulsing());
  c::BreakawayPulse<float> moving;  // never at rest since the end-game began: the arrival
  tick(moving, p, kError, kLurch);
  EXPECT_FALSE(moving.pulsing());
  tick(b, p, kError, 0.0f);
  tick(b, p, kError, kLurch, false);  // the profile runs (or the error is beyond near_band)
  EXPECT_FALSE(b.pulsing());
  p.enabled = false;
  tick(b, p, kError, 0.0f);
  tick(b, p, kError, kLurch);
  EXPECT_FALSE(b.pulsing());
}

TEST(ProductSmcBreakawayPulse, SideFromRestPulsesALurchThatHasCrossedTheTarget) {
  // At rest a count short; by the time the speed estimate passes the trigger the reading
  // is past the target. Judged by the error's side at rest the lurch gets its pulse; by
  // the error at the trigger (the default) it does not.
  const float short_m = 10e-6f;
  for (const bool side_from_rest : {true, false}) {
    c::BreakawayPulseParams<float> p;
    p.side_from_rest = side_from_rest;
    c::BreakawayPulse<float> b;
    tick(b, p, short_m, 0.0f);
    tick(b, p, -5.0f * short_m, kLurch);  // crossed, still running the way it broke away
    EXPECT_EQ(b.pulsing(), side_from_rest);
    if (side_from_rest) {
      EXPECT_FLOAT_EQ(b.command(p), -p.amplitude);
    }
    c::BreakawayPulse<float> back;  // a piston that moves back away from the target: none
    tick(back, p, short_m, 0.0f);
    tick(back, p, 2.0f * short_m, -kLurch);
    EXPECT_FALSE(back.pulsing());
  }
}

TEST(ProductSmcBreakawayPulse, TriggerLoweredByTheCountAllowance) {
  c::BreakawayPulseParams<float> p;
  // 15 mm/s less 1.4 counts per 2 ms tick: 8 mm/s with a 10 um count, 14.3 with 1 um.
  EXPECT_NEAR(c::breakaway_trigger_speed(p, 10e-6f, kDt), 0.008f, 1e-6f);
  EXPECT_NEAR(c::breakaway_trigger_speed(p, 1e-6f, kDt), 0.0143f, 1e-6f);
  EXPECT_FLOAT_EQ(c::breakaway_trigger_speed(p, 1e-3f, kDt), 0.0f);  // never below 0
  p.trigger_count_allowance = 0.0f;
  EXPECT_FLOAT_EQ(c::breakaway_trigger_speed(p, 10e-6f, kDt), p.trigger_speed_m_s);
}

TEST(ProductSmcBreakawayPulse, ProfileSpeedWatchesSlowProfilesNearTheTargetOnly) {
  c::BreakawayPulseParams<float> p;
  const float near_band = 1e-3f;
  EXPECT_TRUE(c::breakaway_pulse_active(p, true, true, 0.0f, kError, near_band));
  EXPECT_FALSE(c::breakaway_pulse_active(p, false, true, 0.001f, kError, near_band));  // off
  p.profile_speed_m_s = 0.02f;
  EXPECT_TRUE(c::breakaway_pulse_active(p, false, true, 0.01f, kError, near_band));
  EXPECT_TRUE(c::breakaway_pulse_active(p, false, true, -0.01f, -kError, near_band));
  EXPECT_FALSE(c::breakaway_pulse_active(p, false, true, 0.05f, kError, near_band));  // fast
  EXPECT_FALSE(c::breakaway_pulse_active(p, false, true, 0.01f, 2e-3f, near_band));   // far
  EXPECT_FALSE(
      c::breakaway_pulse_active(p, false, false, 0.01f, kError, near_band));  // no end-game
}

TEST(ProductSmc, BreakawayPulseOwnsTheValveThroughTheHold) {
  // At rest 0.2 mm short, then the reading runs 0.1 mm a tick towards the target and past
  // it: the law sends the pulse against the motion beyond its overlap compensation, where
  // the hold would give the closed centre as the reading passes the target.
  for (const bool on : {true, false}) {
    c::ProductSmc<float> law;
    law.params().breakaway_pulse.enabled = on;
    const float target = 0.1f;
    for (int i = 0; i < 100; ++i) law.update(reading(target - kError, target));
    bool pulsed = false;
    float u = 0.0f;
    for (int i = 1; i <= 3 && !pulsed; ++i) {
      u = law.update(reading(target - kError + i * 0.1e-3f, target));
      pulsed = law.signals().breakaway_pulse;
    }
    const auto& p = law.params();
    if (on) {
      ASSERT_TRUE(pulsed);
      EXPECT_FLOAT_EQ(u, -(p.breakaway_pulse.amplitude + p.overlap_scale * p.model.valve_overlap));
    } else {
      EXPECT_FALSE(pulsed);
    }
  }
}

TEST(ProductSmc, BreakawayPulseDuringASlowProfileWithProfileSpeed) {
  // A small move: the demand still runs at 5 mm/s when the piston, at rest 0.2 mm short,
  // breaks away. Only with profile_speed does the pulse come before the profile's end.
  for (const float profile_speed : {0.02f, 0.0f}) {
    c::ProductSmc<float> law;
    law.params().breakaway_pulse.profile_speed_m_s = profile_speed;
    const float target = 0.1f;
    auto in = reading(target - kError, target);
    in.y_d_dot_m_s = 0.005f;
    for (int i = 0; i < 100; ++i) law.update(in);
    bool pulsed = false;
    for (int i = 1; i <= 3 && !pulsed; ++i) {
      in = reading(target - kError + i * 0.05e-3f, target);
      in.y_d_dot_m_s = 0.005f;
      law.update(in);
      pulsed = law.signals().breakaway_pulse;
    }
    EXPECT_EQ(pulsed, profile_speed > 0.0f);
  }
}

TEST(ProductSmcEndgame, HoldOnCrossingWaitsForTheReadingPastTheTarget) {
  c::EndgameParams<float> p;
  const float far = 5.0f * p.count_m;
  const float below = 0.4f * p.count_m;  // the reading one count below the target
  const float above = -0.4f * p.count_m;
  c::Endgame<float> plain;
  plain.update(p, true, far, 0.0f, kDt);
  plain.update(p, true, below, 0.0f, kDt);
  EXPECT_TRUE(plain.holding());  // the first count of the window it reaches
  p.hold_on_crossing = true;
  c::Endgame<float> g;
  g.update(p, true, far, 0.0f, kDt);
  g.update(p, true, below, 0.0f, kDt);
  EXPECT_FALSE(g.holding());
  g.update(p, true, above, 0.0f, kDt);  // crossed
  EXPECT_TRUE(g.holding());
  c::Endgame<float> from_above;
  from_above.update(p, true, -far, 0.0f, kDt);
  from_above.update(p, true, above, 0.0f, kDt);
  EXPECT_FALSE(from_above.holding());
  from_above.update(p, true, below, 0.0f, kDt);
  EXPECT_TRUE(from_above.holding());
}

TEST(ProductSmcLearnedGain, UpscaleBoundedByTheLoopHeadroomDownscaleNot) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  // Learn the opposed direction at half and the assisted one at twice the nominal speed.
  const float kv = 2.0f, overlap = 0.015f;
  for (int i = 0; i < 300; ++i)
    l.update(p, 4.0f, 0.5f * kv * (-0.1f + overlap), 0.0f, kv, overlap, true, -0.1f, kDt);
  for (int i = 0; i < 300; ++i)
    l.update(p, 4.0f, 2.0f * kv * (0.1f - overlap), 0.0f, kv, overlap, true, 0.1f, kDt);
  EXPECT_NEAR(l.scale(p, -0.1f, 1.2f), 2.0f, 0.05f);  // no bound by default
  p.upscale_bandwidth_factor = 1.0f;
  EXPECT_NEAR(l.scale(p, -0.1f, 1.2f), 1.2f, 1e-6f);
  EXPECT_FLOAT_EQ(l.scale(p, -0.1f, 0.5f), 1.0f);      // no headroom: at least nominal
  EXPECT_NEAR(l.scale(p, -0.1f, 10.0f), 2.0f, 0.05f);  // headroom enough: learned
  EXPECT_NEAR(l.scale(p, 0.1f, 0.5f), 0.5f, 0.01f);    // the downscale is not bounded
}

}  // namespace
