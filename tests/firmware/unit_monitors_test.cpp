// The following-error and supply-pressure monitors on their own, at and around every
// threshold, for both signs of the error and both orders of the chamber pressures.
#include "firmware/unit/supervision/monitors.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace {

using namespace servopneu::fw::unit;

constexpr std::uint32_t kTickUs = 2000;

// ---------------------------------------------------------------- following error
constexpr std::uint32_t kWindowNm = 5'000'000;  // 5 mm
constexpr std::uint32_t kTimeoutUs = 100'000;   // 100 ms: the 50th tick outside trips

// Ticks until the monitor trips for a constant error, or -1 within `max_ticks`.
int ticks_to_trip(float error_m, int max_ticks = 200) {
  FollowingErrorMonitor<float> m;
  for (int k = 1; k <= max_ticks; ++k) {
    if (m.update(true, error_m, kWindowNm, kTimeoutUs, kTickUs).trip) return k;
  }
  return -1;
}

TEST(FollowingErrorMonitor, TripsAfterTheTimeoutForBothSigns) {
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    EXPECT_EQ(ticks_to_trip(sign * 0.0051f), 50);
    EXPECT_EQ(ticks_to_trip(sign * 0.5f), 50);  // far outside: the same timeout
    FollowingErrorMonitor<float> m;
    const MonitorResult first = m.update(true, sign * 0.0051f, kWindowNm, kTimeoutUs, kTickUs);
    EXPECT_TRUE(first.warning);  // outside at once, not yet for long enough
    EXPECT_FALSE(first.trip);
  }
}

TEST(FollowingErrorMonitor, AtOrInsideTheWindowNeverTripsForEitherSign) {
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    EXPECT_EQ(ticks_to_trip(sign * 0.005f), -1);  // exactly at the window: inside
    EXPECT_EQ(ticks_to_trip(sign * 0.0049f), -1);
    EXPECT_EQ(ticks_to_trip(0.0f), -1);
    FollowingErrorMonitor<float> m;
    EXPECT_FALSE(m.update(true, sign * 0.005f, kWindowNm, kTimeoutUs, kTickUs).warning);
  }
}

TEST(FollowingErrorMonitor, AnErrorThatChangesSignStaysOutside) {
  // Overshooting through the window to the other side is still outside: the timer runs on.
  FollowingErrorMonitor<float> m;
  int k = 0;
  bool trip = false;
  while (!trip && k < 200) {
    ++k;
    trip = m.update(true, k % 2 == 0 ? 0.006f : -0.006f, kWindowNm, kTimeoutUs, kTickUs).trip;
  }
  EXPECT_EQ(k, 50);
}

TEST(FollowingErrorMonitor, ComingBackInsideRestartsTheTimer) {
  for (const float sign : {1.0f, -1.0f}) {
    SCOPED_TRACE(sign);
    FollowingErrorMonitor<float> m;
    for (int k = 0; k < 49; ++k) {
      EXPECT_FALSE(m.update(true, sign * 0.006f, kWindowNm, kTimeoutUs, kTickUs).trip);
    }
    EXPECT_FALSE(m.update(true, sign * 0.004f, kWindowNm, kTimeoutUs, kTickUs).warning);
    for (int k = 0; k < 49; ++k) {
      EXPECT_FALSE(m.update(true, sign * 0.006f, kWindowNm, kTimeoutUs, kTickUs).trip);
    }
    EXPECT_TRUE(m.update(true, sign * 0.006f, kWindowNm, kTimeoutUs, kTickUs).trip);
  }
}

TEST(FollowingErrorMonitor, OffWhenInactiveOrWindowZero) {
  for (const float sign : {1.0f, -1.0f}) {
    FollowingErrorMonitor<float> m;
    for (int k = 0; k < 100; ++k) {
      EXPECT_FALSE(m.update(false, sign * 0.5f, kWindowNm, kTimeoutUs, kTickUs).warning);
      EXPECT_FALSE(m.update(true, sign * 0.5f, 0, kTimeoutUs, kTickUs).trip);
    }
  }
}

// ---------------------------------------------------------------- supply pressure
constexpr std::uint32_t kSupplyMinPa = 200'000;
constexpr std::uint32_t kLowTimeUs = 500'000;  // the 250th low tick trips

int ticks_to_low_supply(float pa_pa, float pb_pa, int max_ticks = 400) {
  SupplyPressureMonitor<float> m;
  for (int k = 1; k <= max_ticks; ++k) {
    if (m.update(true, true, pa_pa, pb_pa, kSupplyMinPa, kLowTimeUs, kTickUs).trip) return k;
  }
  return -1;
}

TEST(SupplyPressureMonitor, OneChamberAtSupplyIsEnoughWhicheverItIs) {
  // During a move one chamber exhausts towards atmosphere while the other fills: the
  // higher one shows the supply is there.
  EXPECT_EQ(ticks_to_low_supply(4e5f, 1.05e5f), -1);
  EXPECT_EQ(ticks_to_low_supply(1.05e5f, 4e5f), -1);
  EXPECT_EQ(ticks_to_low_supply(2e5f, 1.0e5f), -1);  // exactly at the minimum: not low
  EXPECT_EQ(ticks_to_low_supply(1.0e5f, 2e5f), -1);
  SupplyPressureMonitor<float> m;
  EXPECT_FALSE(m.update(true, true, 1.05e5f, 4e5f, kSupplyMinPa, kLowTimeUs, kTickUs).warning);
}

TEST(SupplyPressureMonitor, BothChambersLowTripsAfterItsTime) {
  EXPECT_EQ(ticks_to_low_supply(1.99e5f, 1.2e5f), 250);
  EXPECT_EQ(ticks_to_low_supply(1.2e5f, 1.99e5f), 250);
  SupplyPressureMonitor<float> m;
  const MonitorResult first =
      m.update(true, true, 1.2e5f, 1.1e5f, kSupplyMinPa, kLowTimeUs, kTickUs);
  EXPECT_TRUE(first.warning);
  EXPECT_FALSE(first.trip);
}

TEST(SupplyPressureMonitor, SilentWithoutSensorsOrWhileNotDriving) {
  SupplyPressureMonitor<float> m;
  for (int k = 0; k < 400; ++k) {
    EXPECT_FALSE(m.update(true, false, 1e5f, 1e5f, kSupplyMinPa, kLowTimeUs, kTickUs).warning);
    EXPECT_FALSE(m.update(false, true, 1e5f, 1e5f, kSupplyMinPa, kLowTimeUs, kTickUs).trip);
    EXPECT_FALSE(m.update(true, true, 1e5f, 1e5f, kSupplyMinPa, 0, kTickUs).trip);
  }
}

}  // namespace
