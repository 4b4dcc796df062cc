// The adaptive-window speed on encoder readings: slow creep, one count's step after rest, a
// constant speed, a change of speed.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/estimation/adaptive_window_speed.hpp"

namespace est = servopneu::fw::estimation;

namespace {

constexpr double kDt = 0.002;
constexpr double kCount = 10e-6;  // a 0.01 mm incremental encoder, floor(x / count)

float reading(double x_m) {
  return static_cast<float>(std::floor(x_m / kCount) * kCount);
}

est::AdaptiveWindowSpeedParams<float> window(int ticks) {
  est::AdaptiveWindowSpeedParams<float> p;
  p.max_ticks = ticks;
  return p;
}

}  // namespace

TEST(AdaptiveWindowSpeed, OneCountAfterRestReadsAsOneCountOverTheWindow) {
  est::AdaptiveWindowSpeed<float> s;
  const auto p = window(25);
  for (int k = 0; k < 40; ++k) EXPECT_EQ(s.update(p, 0.03f, float(kCount), float(kDt)), 0.0f);
  const float v = s.update(p, 0.03f + float(kCount), float(kCount), float(kDt));
  // A difference reads 5 mm/s; over the full window it is one count in 50 ms.
  EXPECT_EQ(s.window_ticks(), 25);
  EXPECT_NEAR(v, kCount / (25 * kDt), 1e-6);
}

TEST(AdaptiveWindowSpeed, ACreepAtOneMillimetrePerSecondReadsWithoutBursts) {
  est::AdaptiveWindowSpeed<float> s;
  const auto p = window(25);
  const double v_true = 1e-3;  // one count every 5 ticks
  double worst = 0;
  for (int k = 0; k < 500; ++k) {
    const float v = s.update(p, reading(0.03 + v_true * k * kDt), float(kCount), float(kDt));
    if (k > 50) worst = std::fmax(worst, std::fabs(v - v_true));
  }
  // Within half of the true speed on every tick, where a difference swings 0 <-> 5 mm/s.
  EXPECT_LT(worst, 0.5 * v_true);
}

TEST(AdaptiveWindowSpeed, AConstantSpeedIsReadToTheCountOverTheWindow) {
  est::AdaptiveWindowSpeed<float> s;
  const auto p = window(25);
  const double v_true = 0.1;  // 20 counts a tick
  float v = 0;
  for (int k = 0; k < 100; ++k)
    v = s.update(p, reading(0.03 + v_true * k * kDt), float(kCount), float(kDt));
  EXPECT_EQ(s.window_ticks(), 25);
  EXPECT_NEAR(v, v_true, kCount / (25 * kDt));
}

TEST(AdaptiveWindowSpeed, ALurchShortensTheWindowAtOnce) {
  est::AdaptiveWindowSpeed<float> s;
  const auto p = window(25);
  for (int k = 0; k < 30; ++k) s.update(p, reading(0.03), float(kCount), float(kDt));
  // At rest, then 50 mm/s (10 counts a tick): the third tick of the lurch reads it within
  // 2 counts a tick (10 mm/s), and the window is no longer than the lurch.
  float v = 0;
  for (int k = 1; k <= 3; ++k)
    v = s.update(p, reading(0.03 + 0.05 * k * kDt), float(kCount), float(kDt));
  EXPECT_LE(s.window_ticks(), 3);
  EXPECT_NEAR(v, 0.05, 0.01);
}

TEST(AdaptiveWindowSpeed, OffReadsNothingAndBoundsAreChecked) {
  est::AdaptiveWindowSpeed<float> s;
  for (int k = 0; k < 10; ++k)
    EXPECT_EQ(s.update(window(0), reading(0.001 * k), float(kCount), float(kDt)), 0.0f);
  EXPECT_TRUE(est::AdaptiveWindowSpeed<float>::valid(window(0)));
  EXPECT_TRUE(est::AdaptiveWindowSpeed<float>::valid(window(63)));
  EXPECT_FALSE(est::AdaptiveWindowSpeed<float>::valid(window(64)));
  EXPECT_FALSE(est::AdaptiveWindowSpeed<float>::valid(window(-1)));
  auto p = window(10);
  p.band_counts = -1;
  EXPECT_FALSE(est::AdaptiveWindowSpeed<float>::valid(p));
}
