// The demand's clock held while the piston sticks (firmware/control/smc_demand_warp.hpp), and
// the product law's use of it.
#include <gtest/gtest.h>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_demand_warp.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;

constexpr float kDt = 0.002f;
constexpr float kSpeed = 0.03f;  // m/s, a small move's profile speed

// The demand of a ramp at kSpeed from 0 at tick i, the piston at y_m at rest.
ControlInput<float> ramp(int i, float y_m) {
  ControlInput<float> in;
  in.dt_s = kDt;
  in.y_d_m = kSpeed * kDt * static_cast<float>(i);
  in.y_d_dot_m_s = kSpeed;
  in.y_m = y_m;
  in.e_m = in.y_d_m - y_m;
  in.e_dot_m_s = kSpeed;
  return in;
}

TEST(SmcDemandWarp, AStuckPistonHoldsTheClockUpToTheLargestLag) {
  c::DemandWarpParams<float> p;
  p.enabled = true;
  c::DemandWarp<float> w;
  w.reset();
  const int max_lag_ticks = static_cast<int>(p.max_lag_s / kDt + 0.5f);
  ControlInput<float> out;
  int i = 0;
  // The piston stuck at 0: the replay falls behind while its error is beyond lag_start.
  for (; i < 200 && w.lag_ticks() < static_cast<float>(max_lag_ticks) - 0.5f; ++i) {
    out = w.apply(p, ramp(i, 0.0f), 0.0f);
    // The error the law sees stays within lag_stop and a tick's step of the demand.
    EXPECT_LE(out.e_m, p.lag_stop_m + kSpeed * kDt + 1e-7f) << "tick " << i;
    EXPECT_FLOAT_EQ(out.e_m, out.y_d_m - 0.0f);
  }
  // The demand itself ran on: the replay is max_lag behind it, and held while it got there.
  const float demand_m = ramp(i - 1, 0.0f).y_d_m;
  EXPECT_GT(demand_m, p.lag_stop_m + 0.0003f);
  EXPECT_NEAR(demand_m - out.y_d_m, kSpeed * p.max_lag_s, kSpeed * kDt * 1.5f);
  // At the largest lag the clock runs at full rate again: the error grows with the demand.
  for (int k = 0; k < 20; ++k, ++i) out = w.apply(p, ramp(i, 0.0f), 0.0f);
  EXPECT_FLOAT_EQ(w.rate(), 1.0f);
  EXPECT_FLOAT_EQ(out.y_d_dot_m_s, kSpeed);
  EXPECT_NEAR(ramp(i - 1, 0.0f).y_d_m - out.y_d_m, kSpeed * p.max_lag_s, kSpeed * kDt * 1.5f);
}

TEST(SmcDemandWarp, AMovingPistonOrOffLeavesTheDemandAsItIs) {
  c::DemandWarpParams<float> p;
  p.enabled = true;
  c::DemandWarp<float> moving;
  c::DemandWarp<float> off;
  c::DemandWarpParams<float> p_off;
  p_off.enabled = false;
  for (int i = 0; i < 100; ++i) {
    // Far behind, but sliding faster than stuck_speed: the clock runs on.
    const ControlInput<float> in = ramp(i, -0.001f);
    const ControlInput<float> a = moving.apply(p, in, 2.0f * p.stuck_speed_m_s);
    EXPECT_FLOAT_EQ(a.y_d_m, in.y_d_m) << "tick " << i;
    EXPECT_FLOAT_EQ(a.e_m, in.e_m);
    const ControlInput<float> b = off.apply(p_off, in, 0.0f);
    EXPECT_FLOAT_EQ(b.y_d_m, in.y_d_m);
    EXPECT_FLOAT_EQ(b.y_d_dot_m_s, in.y_d_dot_m_s);
  }
  EXPECT_FLOAT_EQ(moving.lag_ticks(), 0.0f);
}

TEST(SmcDemandWarp, TheReplayEndsOnTheTargetAndCatchesUpAtRest) {
  c::DemandWarpParams<float> p;
  p.enabled = true;
  c::DemandWarp<float> w;
  w.reset();
  int i = 0;
  for (; i < 30; ++i) w.apply(p, ramp(i, 0.0f), 0.0f);
  ASSERT_GT(w.lag_ticks(), 1.0f);
  // The demand stops at its target; the piston follows it there, the replay plays out.
  const float target_m = ramp(i - 1, 0.0f).y_d_m;
  ControlInput<float> rest;
  rest.dt_s = kDt;
  rest.y_d_m = target_m;
  rest.y_m = target_m;
  ControlInput<float> out;
  for (int k = 0; k < 40; ++k) out = w.apply(p, rest, 0.0f);
  EXPECT_FLOAT_EQ(w.lag_ticks(), 0.0f);
  EXPECT_FLOAT_EQ(out.y_d_m, target_m);
  EXPECT_EQ(out.y_d_dot_m_s, 0.0f);  // exactly at rest: the end-game sees the profile ended
  EXPECT_EQ(out.y_d_ddot_m_s2, 0.0f);
  EXPECT_FLOAT_EQ(out.e_m, 0.0f);
}

TEST(SmcDemandWarp, TheProductLawDoesNotWindUpTheErrorOfAStuckPiston) {
  // The law on a ramp with the piston stuck at 0: with the held clock its line asks for less.
  c::ProductSmcParams<float> p;
  p.demand_warp.enabled = false;
  c::ProductSmc<float> plain(p);
  p.demand_warp.enabled = true;
  c::ProductSmc<float> held(p);
  float s_plain = 0.0f;
  float s_held = 0.0f;
  for (int i = 0; i < 10; ++i) {
    plain.update(ramp(i, 0.0f));
    held.update(ramp(i, 0.0f));
    s_plain = plain.signals().s_m_s;
    s_held = held.signals().s_m_s;
  }
  EXPECT_GT(s_plain, 0.0f);
  EXPECT_GT(s_held, 0.0f);
  EXPECT_LT(s_held, 0.8f * s_plain);
}

}  // namespace
