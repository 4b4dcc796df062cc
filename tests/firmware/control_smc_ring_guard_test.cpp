// The speed loop's ring guard (firmware/control/smc_ring_guard.hpp): the reaching bandwidth
// lowered while the valve command rings, and the product law's use of it.
#include <gtest/gtest.h>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_ring_guard.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

constexpr float kDt = 0.002f;

// A command swinging between +-amplitude, a half-period of half_period_ticks, for ticks.
void swing(c::RingGuard<float>& g, const c::RingGuardParams<float>& p, float amplitude,
           int half_period_ticks, int ticks, bool sampled = true) {
  for (int i = 0; i < ticks; ++i) {
    const float u = (i / half_period_ticks) % 2 == 0 ? amplitude : -amplitude;
    g.update(p, u, sampled, kDt);
  }
}

TEST(SmcRingGuard, ARingLowersTheBandwidthDownToItsBound) {
  const c::RingGuardParams<float> p;
  c::RingGuard<float> g;
  g.reset();
  EXPECT_EQ(g.factor(), 1.0f);
  // 20 Hz at +-0.4 (a half-period of 12 ticks): 4 reversals within 0.2 s after 60 ms.
  swing(g, p, 0.4f, 12, 50);
  // Between detections it comes back at recovery_per_s (0.05 per s: 0.0002 in 4 ms).
  EXPECT_NEAR(g.factor(), p.step, 0.001f);
  // Ringing on, it goes down step by step to its bound and no further.
  swing(g, p, 0.4f, 12, 1000);
  EXPECT_GE(g.factor(), p.min_factor);
  EXPECT_NEAR(g.factor(), p.min_factor, 0.005f);
}

TEST(SmcRingGuard, AProfileSmallCommandsAndOtherPartsDoNotCount) {
  const c::RingGuardParams<float> p;
  c::RingGuard<float> g;
  g.reset();
  // Accelerate, decelerate, land: 2 reversals.
  for (int i = 0; i < 100; ++i) g.update(p, 0.8f, true, kDt);
  for (int i = 0; i < 50; ++i) g.update(p, -0.5f, true, kDt);
  for (int i = 0; i < 50; ++i) g.update(p, 0.3f, true, kDt);
  EXPECT_EQ(g.factor(), 1.0f);
  // The end-game's small creep and pulses hunting either way.
  swing(g, p, 0.05f, 5, 500);
  EXPECT_EQ(g.factor(), 1.0f);
  // Large pulses that are not the line's (sampled false).
  swing(g, p, 0.5f, 5, 500, false);
  EXPECT_EQ(g.factor(), 1.0f);
  // A slow swing (2 Hz): never 4 reversals within 0.2 s.
  swing(g, p, 0.5f, 125, 2000);
  EXPECT_EQ(g.factor(), 1.0f);
  // A stick-slip lurch's swings at 20 Hz that die out (seed 1's twin 7 on an M5 valve).
  const float lurch[] = {-1.0f, 0.16f, -0.47f, 0.21f, -0.24f, 0.17f, -0.16f};
  for (float u : lurch)
    for (int i = 0; i < 12; ++i) g.update(p, u, true, kDt);
  EXPECT_EQ(g.factor(), 1.0f);
  // The same at the same rate, growing (twin 45's ring, 1/8-LF): lowered.
  const float ring[] = {0.19f, -0.29f, 0.36f, -0.41f, 0.54f, -0.63f};
  for (float u : ring)
    for (int i = 0; i < 12; ++i) g.update(p, u, true, kDt);
  EXPECT_LT(g.factor(), 1.0f);
}

TEST(SmcRingGuard, ComesBackOnceQuietAndIsOneWhenOff) {
  const c::RingGuardParams<float> p;
  c::RingGuard<float> g;
  g.reset();
  swing(g, p, 0.4f, 12, 50);
  ASSERT_LT(g.factor(), 1.0f);
  const float lowered = g.factor();
  for (int i = 0; i < 500; ++i) g.update(p, 0.0f, true, kDt);  // 1 s quiet
  EXPECT_NEAR(g.factor(), lowered + p.recovery_per_s * 1.0f, 0.02f);
  for (int i = 0; i < 10000; ++i) g.update(p, 0.0f, true, kDt);  // 20 s
  EXPECT_EQ(g.factor(), 1.0f);
  c::RingGuardParams<float> off = p;
  off.enabled = false;
  swing(g, off, 0.4f, 12, 1000);
  EXPECT_EQ(g.factor(), 1.0f);
  EXPECT_TRUE(c::valid(p));
  c::RingGuardParams<float> bad = p;
  bad.reversals = 9;  // more than the guard keeps
  EXPECT_FALSE(c::valid(bad));
}

// The law's speed-loop term while the demand runs away from a resting piston, after the
// law's command was made to ring for 0.1 s by a demand swinging at 20 Hz.
float reaching_term_after_ring(bool guarded) {
  c::ProductSmc<float> law;
  law.params().ring_guard.enabled = guarded;
  ControlInput<float> in;
  in.y_m = 0.1f;
  in.dt_s = kDt;
  for (int i = 0; i < 60; ++i) {
    in.y_d_m = 0.1f;
    in.y_d_dot_m_s = (i / 12) % 2 == 0 ? 0.6f : -0.6f;  // a command of about +-0.23
    in.e_m = in.y_d_m - in.y_m;
    law.update(in);
  }
  in.y_d_dot_m_s = 0.05f;
  law.update(in);
  return law.signals().u_smc;
}

TEST(ProductSmc, RingGuardLowersTheSpeedLoopGainAfterARing) {
  c::ProductSmc<float> law;
  const float plain = reaching_term_after_ring(false);
  const float guarded = reaching_term_after_ring(true);
  EXPECT_GT(plain, 0.0f);
  // The bandwidth bounds k_s on the nominal axis (k_s w_n > B at mid-stroke), so the term
  // follows the factor.
  EXPECT_LT(guarded, 0.8f * plain);
  EXPECT_GT(guarded, 0.3f * plain);
}

}  // namespace
