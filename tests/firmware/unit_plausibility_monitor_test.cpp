// The position plausibility monitor on its own: what an axis can do never trips it
// (quantized fast moves, hard accelerations, one jump), noise on the reading does.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "firmware/unit/supervision/monitors.hpp"

namespace {

using servopneu::fw::unit::PositionPlausibilityMonitor;

constexpr float kTickS = 0.002f;
constexpr float kCountM = 10e-6f;  // the incremental encoder's count

float quantized(double x_m) {
  return static_cast<float>(std::floor(x_m / kCountM) * kCountM);
}

// Ticks until the first trip for x(t), or -1.
template <typename Trajectory>
int ticks_to_trip(Trajectory x_at, int ticks) {
  PositionPlausibilityMonitor<float> m;
  for (int k = 0; k < ticks; ++k) {
    if (m.update(true, quantized(x_at(k * double{kTickS})), kTickS, kCountM).trip) return k;
  }
  return -1;
}

TEST(PositionPlausibilityMonitor, QuantizedFastMovesAndHardAccelerationsNeverTrip) {
  EXPECT_EQ(ticks_to_trip([](double) { return 0.1; }, 1000), -1);
  EXPECT_EQ(ticks_to_trip([](double t) { return 0.1 + 0.5 * t; }, 1000), -1);  // 0.5 m/s
  // 400 m/s^2 (beyond a light piston at full supply, no load) in a 100 Hz oscillation.
  EXPECT_EQ(ticks_to_trip(
                [](double t) {
                  return 0.1 + 400 / std::pow(2 * M_PI * 100, 2) * std::sin(2 * M_PI * 100 * t);
                },
                1000),
            -1);
}

TEST(PositionPlausibilityMonitor, OneJumpIsToleratedARunOfThemIsNot) {
  // A 5 mm step of the reading (an end-stop bounce, a late interrupt): two implausible
  // second differences, then plausible again.
  EXPECT_EQ(ticks_to_trip([](double t) { return t < 0.1 ? 0.1 : 0.105; }, 1000), -1);
  // Three such jumps within a few ticks trip.
  EXPECT_GT(ticks_to_trip(
                [](double t) {
                  const int k = static_cast<int>(std::lround(t / kTickS));
                  return (k >= 50 && k % 2 == 0) ? 0.105 : 0.1;
                },
                1000),
            0);
}

TEST(PositionPlausibilityMonitor, OneMillimetreOfNoiseTripsWithinTwentyTicks) {
  std::mt19937 engine(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  PositionPlausibilityMonitor<float> m;
  int tripped_at = -1;
  for (int k = 0; k < 100 && tripped_at < 0; ++k) {
    if (m.update(true, quantized(0.1 + noise(engine)), kTickS, kCountM).trip) tripped_at = k;
  }
  EXPECT_GE(tripped_at, 2);
  EXPECT_LE(tripped_at, 20);
}

TEST(PositionPlausibilityMonitor, TheCauseClearsOnceTheReadingIsPlausibleAgain) {
  PositionPlausibilityMonitor<float> m;
  for (int k = 0; k < 10; ++k) m.update(true, k % 2 ? 0.1f : 0.11f, kTickS, kCountM);
  EXPECT_TRUE(m.update(true, 0.1f, kTickS, kCountM).cause_present);
  bool present = true;
  for (int k = 0; k < 100; ++k) present = m.update(true, 0.1f, kTickS, kCountM).cause_present;
  EXPECT_FALSE(present);
}

TEST(PositionPlausibilityMonitor, ALateTickIsJudgedOnItsMeasuredPeriod) {
  // 0.3 m/s, one tick 20 ms late: the reading moved 6 mm in it, which is plausible.
  PositionPlausibilityMonitor<float> m;
  double x = 0.1;
  for (int k = 0; k < 200; ++k) {
    const float dt = (k % 50 == 25) ? 0.022f : kTickS;
    x += 0.3 * dt;
    EXPECT_FALSE(m.update(true, quantized(x), dt, kCountM).trip) << k;
  }
}

}  // namespace
