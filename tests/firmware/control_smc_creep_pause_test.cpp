// The product law's creep pause (smc_creep_pause.hpp) and crawl approach (smc_crawl.hpp),
// and their hooks in product_smc.hpp.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_crawl.hpp"
#include "firmware/control/smc_creep_pause.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::reading;

constexpr float kDt = 0.002f;
constexpr float kCount = 10e-6f;

c::CreepPauseParams<float> on() {
  c::CreepPauseParams<float> p;
  p.enabled = true;
  return p;
}

TEST(ProductSmcCreepPause, EachCountOfProgressClosesTheValveForTheWindow) {
  const auto p = on();
  c::CreepPause<float> pause;
  pause.update(p, true, 20 * kCount, 0.0f, kCount, kDt);  // stuck 20 counts short
  EXPECT_FALSE(pause.pausing());
  pause.update(p, true, 19 * kCount, 0.0f, kCount, kDt);  // one count nearer
  EXPECT_TRUE(pause.pausing());
  // window 20 ms: this tick and nine more of no progress, then the force may grow again.
  int ticks = 1;
  while (ticks < 100) {
    pause.update(p, true, 19 * kCount, 0.0f, kCount, kDt);
    if (!pause.pausing()) break;
    ++ticks;
  }
  EXPECT_EQ(ticks, 10);
  pause.update(p, true, 20 * kCount, 0.0f, kCount, kDt);  // a count back: no progress
  EXPECT_FALSE(pause.pausing());
  pause.update(p, true, 19 * kCount, 0.0f, kCount, kDt);  // not nearer than before
  EXPECT_FALSE(pause.pausing());
  pause.update(p, true, 18 * kCount, 0.0f, kCount, kDt);
  EXPECT_TRUE(pause.pausing());
}

TEST(ProductSmcCreepPause, NotWhenFastInactiveAcrossTheTargetOrOff) {
  auto p = on();
  c::CreepPause<float> pause;
  pause.update(p, true, 20 * kCount, 0.0f, kCount, kDt);
  pause.update(p, true, 15 * kCount, 2.0f * p.max_speed_m_s, kCount, kDt);  // a lurch
  EXPECT_FALSE(pause.pausing());
  pause.update(p, true, -3 * kCount, 0.0f, kCount, kDt);  // past the target: a new approach
  EXPECT_FALSE(pause.pausing());
  pause.update(p, false, -2 * kCount, 0.0f, kCount, kDt);  // the profile runs again
  EXPECT_FALSE(pause.pausing());
  p.enabled = false;
  pause.update(p, true, 20 * kCount, 0.0f, kCount, kDt);
  pause.update(p, true, 19 * kCount, 0.0f, kCount, kDt);
  EXPECT_FALSE(pause.pausing());
}

TEST(ProductSmc, CreepPauseClosesTheValveAndFreezesTheCreep) {
  // At rest 0.2 mm short after the profile the creep builds the command; one count of
  // progress then gives the closed centre, and the command after the pause starts from the
  // creep it had, not from one grown through the pause.
  for (const bool enabled : {true, false}) {
    c::ProductSmc<float> law;
    law.params().creep_pause.enabled = enabled;
    const float target = 0.1f;
    const float start = target - 20 * kCount;
    float u_before = 0.0f;
    for (int i = 0; i < 100; ++i) u_before = law.update(reading(start, target));
    EXPECT_GT(u_before, law.params().model.valve_overlap);  // the creep pushes towards +x
    const float creep_before = law.signals().creep;
    const float u = law.update(reading(start + kCount, target));
    if (enabled) {
      EXPECT_TRUE(law.signals().creep_pause);
      EXPECT_FLOAT_EQ(u, 0.0f);
      int ticks = 1;
      while (ticks < 100 && law.signals().creep_pause) {
        law.update(reading(start + kCount, target));
        ++ticks;
      }
      EXPECT_EQ(ticks, 11);  // the 20 ms window, then the tick that resumes
      // Frozen through the pause: one tick of growth since (the one that resumes).
      const float rate = law.params().endgame.creep_rate_per_s;
      EXPECT_NEAR(law.signals().creep, creep_before + rate * kDt, 0.1f * rate * kDt);
    } else {
      EXPECT_FALSE(law.signals().creep_pause);
      EXPECT_NE(u, 0.0f);
    }
  }
}

TEST(ProductSmcCrawl, FloorRisesFromTheBandEdgeToTheCrawlSpeed) {
  c::CrawlParams<float> p;
  c::PneumaticAxisModel<float> m;  // 0.2 kg, 18 N: a = 0.3 * 18 / 0.2 = 27 m/s^2
  EXPECT_FLOAT_EQ(c::crawl_speed_m_s(p, m, 1e-3f, kCount), 0.0f);  // off
  p.enabled = true;
  const float a = c::crawl_decel_m_s2(p, m);
  EXPECT_FLOAT_EQ(a, 27.0f);
  EXPECT_FLOAT_EQ(c::crawl_speed_m_s(p, m, 2 * kCount, kCount), 0.0f);  // within the band
  EXPECT_FLOAT_EQ(c::crawl_speed_m_s(p, m, -2 * kCount, kCount), 0.0f);
  EXPECT_NEAR(c::crawl_speed_m_s(p, m, -2.1f * kCount, kCount), std::sqrt(2 * a * 0.1f * kCount),
              1e-5f);
  EXPECT_FLOAT_EQ(c::crawl_speed_m_s(p, m, 1e-3f, kCount), p.speed_m_s);  // bounded
  // The hold's lead: v / (2 a) while crawling, the end-game's own beyond twice the crawl
  // speed, at most the end-game's.
  EXPECT_NEAR(c::crawl_stop_lead_s(p, m, 0.02f, 0.02f), 0.02f / (2 * a), 1e-7f);
  EXPECT_FLOAT_EQ(c::crawl_stop_lead_s(p, m, 0.2f, 0.02f), 0.02f);
  EXPECT_FLOAT_EQ(c::crawl_stop_lead_s(p, m, 0.02f, 1e-4f), 1e-4f);
  p.enabled = false;
  EXPECT_FLOAT_EQ(c::crawl_stop_lead_s(p, m, 0.02f, 0.02f), 0.02f);
}

TEST(ProductSmc, CrawlAsksForAtLeastTheCrawlSpeedAfterTheProfile) {
  // Stuck 5 counts short after the profile: the line's lambda*e is a few mm/s there; with
  // the crawl it asks for the crawl speed (s = e' + approach, e' = 0 at rest).
  float s_m_s[2] = {0.0f, 0.0f};
  for (const bool enabled : {false, true}) {
    c::ProductSmc<float> law;
    law.params().crawl.enabled = enabled;
    const float target = 0.1f;
    for (int i = 0; i < 5; ++i) law.update(reading(target - 5 * kCount, target));
    s_m_s[enabled ? 1 : 0] = law.signals().s_m_s;
  }
  const c::CrawlParams<float> p;
  EXPECT_LT(s_m_s[0], 0.5f * p.speed_m_s);
  EXPECT_NEAR(s_m_s[1], p.speed_m_s, 0.1f * p.speed_m_s);
}

}  // namespace
