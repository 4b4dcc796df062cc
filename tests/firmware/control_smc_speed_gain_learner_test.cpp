// The product law's per-direction speed gain learned from v/u without pressure sensors
// (smc_speed_gain_learner.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_speed_gain_learner.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

constexpr float kDt = 0.002f;
constexpr float kKv = 2.0f;  // nominal speed per unit command, m/s
constexpr float kOverlap = 0.015f;
constexpr float kMaxRatio = 4.0f;

// A valve that gives gain_plus x nominal towards +x and gain_minus x towards -x, lag_ticks
// after the command: the learner sees v for the command it sent then.
void slide(c::SpeedGainLearner<float>& l, const c::SpeedGainLearnerParams<float>& p, float u,
           float gain, float a_m_s2, int ticks) {
  const float v = gain * kKv * (u > 0 ? u - kOverlap : u + kOverlap);
  for (int i = 0; i < ticks; ++i) l.update(p, kMaxRatio, v, a_m_s2, kKv, kOverlap, true, u, kDt);
}

TEST(ProductSmcLearnedGain, LearnsTheSpeedPerCommandOfEachDirectionSeparately) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  slide(l, p, 0.1f, 2.0f, 0.0f, 200);  // the assisted direction: twice the nominal speed
  EXPECT_NEAR(l.rho_plus(), 2.0f, 0.02f);
  EXPECT_FLOAT_EQ(l.rho_minus(), 1.0f);
  EXPECT_NEAR(l.scale(p, 0.2f), 0.5f, 0.01f);
  slide(l, p, -0.1f, 0.5f, 0.0f, 200);  // the opposed one: half
  EXPECT_NEAR(l.rho_minus(), 0.5f, 0.01f);
  EXPECT_NEAR(l.scale(p, -0.2f), 2.0f, 0.05f);
  EXPECT_NEAR(l.rho_plus(), 2.0f, 0.02f);  // kept while the other direction is learned
}

TEST(ProductSmcLearnedGain, IgnoresAcceleratingRestingAndOverlapSamples) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  slide(l, p, 0.1f, 3.0f, 2.0f * p.max_accel_m_s2, 200);  // the speed still lags the command
  EXPECT_FLOAT_EQ(l.rho_plus(), 1.0f);
  l.reset();  // (the first ticks would see the 0.1 sent before)
  slide(l, p, kOverlap + 0.5f * p.min_command, 3.0f, 0.0f, 200);  // within the overlap
  EXPECT_FLOAT_EQ(l.rho_plus(), 1.0f);
  l.reset();
  for (int i = 0; i < 200; ++i) l.update(p, kMaxRatio, 0.3f, 0.0f, kKv, kOverlap, false, 0.1f, kDt);
  EXPECT_FLOAT_EQ(l.rho_plus(), 1.0f);  // not sliding (end-game, hold)
}

// A NaN acceleration or command (a failed sensor read, a law gone wrong) is no sample: the
// learned gain, and with it the command's scale, stays finite.
TEST(ProductSmcLearnedGain, ANanAccelerationOrCommandIsNoSample) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  slide(l, p, 0.1f, 2.0f, NAN, 200);
  EXPECT_FLOAT_EQ(l.rho_plus(), 1.0f);
  for (int i = 0; i < 200; ++i) l.update(p, kMaxRatio, 0.3f, 0.0f, kKv, kOverlap, true, NAN, kDt);
  EXPECT_TRUE(std::isfinite(l.rho_plus()));
  EXPECT_TRUE(std::isfinite(l.rho_minus()));
  EXPECT_TRUE(std::isfinite(l.scale(p, 0.1f)));
  EXPECT_TRUE(std::isfinite(l.scale(p, -0.1f)));
}

TEST(ProductSmcLearnedGain, TakesTheCommandSentTwoTicksBefore) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  // The command alternates between 0.1 and 0.3 and the speed answers the one sent two
  // ticks before (the same as this tick's): the gain is the nominal. Taken against the
  // command of one tick before, the samples would be 0.3x and 3.4x.
  for (int i = 0; i < 400; ++i) {
    const float u = (i % 2 == 0) ? 0.1f : 0.3f;
    l.update(p, kMaxRatio, kKv * (u - kOverlap), 0.0f, kKv, kOverlap, true, u, kDt);
  }
  EXPECT_NEAR(l.rho_plus(), 1.0f, 1e-3f);
}

TEST(ProductSmcLearnedGain, IsBoundedByMaxRatioAndOffGivesOne) {
  c::SpeedGainLearnerParams<float> p;
  c::SpeedGainLearner<float> l;
  l.reset();
  slide(l, p, 0.1f, 20.0f, 0.0f, 500);
  EXPECT_NEAR(l.rho_plus(), kMaxRatio, 1e-3f);
  slide(l, p, -0.1f, 0.01f, 0.0f, 500);
  EXPECT_NEAR(l.rho_minus(), 1.0f / kMaxRatio, 1e-3f);
  p.enabled = false;
  EXPECT_FLOAT_EQ(l.scale(p, 0.3f), 1.0f);
  EXPECT_FLOAT_EQ(l.scale(p, -0.3f), 1.0f);
  l.reset();
  p.enabled = true;
  EXPECT_FLOAT_EQ(l.scale(p, 0.3f), 1.0f);
}

// The law's scale on its command after a piston crept at 4 mm/s for creep_ticks and then
// slid at 0.1 m/s for slide_ticks towards a target 50 mm away (speeds the nominal model does
// not predict from the law's command).
float law_flow_scale(const c::ProductSmcParams<float>& p, bool has_pressures, int creep_ticks,
                     int slide_ticks) {
  c::ProductSmc<float> law(p);
  law.reset();
  const float target = 0.1f;
  float y = 0.05f;
  for (int i = 0; i < creep_ticks + slide_ticks; ++i) {
    ControlInput<float> in;
    in.dt_s = kDt;
    in.y_d_m = target;
    in.y_m = y;
    in.e_m = target - y;
    in.has_pressures = has_pressures;
    in.pa_pa = 3.0e5f;
    in.pb_pa = 3.0e5f;
    law.update(in);
    y += kDt * (i < creep_ticks ? 0.004f : 0.1f);
  }
  return law.signals().flow_scale;
}

// Sliding at 0.1 m/s: without pressures the scale on the command is the learned one, with
// pressures the pressures' one.
float scale_while_sliding(bool enabled, bool has_pressures) {
  c::ProductSmcParams<float> p;
  p.learned_gain.enabled = enabled;
  return law_flow_scale(p, has_pressures, 0, 100);
}

TEST(ProductSmcLearnedGain, TheLawScalesItsCommandByTheLearnedGainWithoutPressures) {
  EXPECT_GT(std::fabs(scale_while_sliding(true, false) - 1.0f), 0.3f);
  EXPECT_FLOAT_EQ(scale_while_sliding(false, false), 1.0f);
  // With pressure readings the pressures' scale wins, learned gain on or off.
  EXPECT_FLOAT_EQ(scale_while_sliding(true, true), scale_while_sliding(false, true));
}

// A piston that sticks and slips shows a fraction of the model's speed per command: the gain
// learned from it scales a stuck piston's command up, and with free_speed a piston sliding
// that fast gets the gain of the fast samples alone (here none yet: nominal).
TEST(ProductSmcLearnedGain, AFreeSlidingPistonGetsTheGainOfTheFastSamples) {
  c::SpeedGainLearnerParams<float> p;
  p.free_speed_m_s = 0.02f;
  c::SpeedGainLearner<float> l;
  l.reset();
  // Creeping at 5 mm/s for a command that gives 0.17 m/s nominal: a tenth of the model's gain.
  slide(l, p, 0.1f, 0.03f, 0.0f, 200);
  EXPECT_NEAR(l.rho_plus(), 1.0f / kMaxRatio, 0.01f);           // bounded by max_ratio
  EXPECT_NEAR(l.scale(p, 0.2f, 1e6f, 0.0f), kMaxRatio, 0.05f);  // at rest: upscaled
  EXPECT_FLOAT_EQ(l.scale(p, 0.2f, 1e6f, 0.3f), 1.0f);          // sliding free: nominal
  EXPECT_FLOAT_EQ(l.scale(p, -0.2f, 1e6f, -0.3f), 1.0f);
  // Fast samples teach the free gain, at the speed it is used for.
  slide(l, p, 0.1f, 0.5f, 0.0f, 200);
  EXPECT_NEAR(l.scale(p, 0.2f, 1e6f, 0.3f), 2.0f, 0.05f);
  // Off (0): one gain at every speed, the slow samples' included.
  c::SpeedGainLearnerParams<float> off = p;
  off.free_speed_m_s = 0.0f;
  c::SpeedGainLearner<float> one;
  one.reset();
  slide(one, off, 0.1f, 0.03f, 0.0f, 200);
  EXPECT_NEAR(one.scale(off, 0.2f, 1e6f, 0.3f), kMaxRatio, 0.05f);
  EXPECT_TRUE(c::valid(p));
  p.free_speed_m_s = -0.01f;
  EXPECT_FALSE(c::valid(p));
}

// Crept for 0.4 s, then slid free for 20 ms.
float scale_after_creep_then_slide(float free_speed_m_s) {
  c::ProductSmcParams<float> p;
  p.learned_gain.free_speed_m_s = free_speed_m_s;
  return law_flow_scale(p, false, 200, 10);
}

TEST(ProductSmcLearnedGain, TheLawGivesAFreeSlidingPistonTheFastSamplesGain) {
  const float one_gain = scale_after_creep_then_slide(0.0f);
  const float free_gain = scale_after_creep_then_slide(0.02f);
  EXPECT_GT(one_gain, 3.0f);  // the creep taught the upscale
  EXPECT_LT(free_gain, 0.6f * one_gain);
}

}  // namespace
