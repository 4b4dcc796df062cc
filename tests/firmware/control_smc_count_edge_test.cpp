// The product law's end-game on the count's edge (smc_endgame.hpp, edge_cross): a piston
// parked on an edge that lies on the settling band's boundary is not held there again.
#include <gtest/gtest.h>

#include "firmware/control/smc_endgame.hpp"

namespace {

namespace c = servopneu::fw::control;

constexpr float kDt = 0.002f;

// The incremental encoder's errors from the reading's middle (reading_offset 0.5): the
// reading one count below the target is +0.5 count, two counts below +1.5, the target's
// own -0.5.
float counts(const c::EndgameParams<float>& p, float n) {
  return n * p.count_m;
}

TEST(ProductSmcCountEdge, AFlickerAcrossTheBandsEdgeIsHeldOnlyAcrossTheTarget) {
  c::EndgameParams<float> p;
  for (const bool on : {false, true}) {
    p.edge_cross = on;
    c::Endgame<float> g;
    g.update(p, true, counts(p, 5.0f), 0.0f, kDt);
    g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
    ASSERT_TRUE(g.holding());
    g.update(p, true, counts(p, 1.5f), 0.0f, kDt);  // the reading steps out across the edge
    EXPECT_FALSE(g.holding());
    g.update(p, true, counts(p, 0.5f), 0.0f, kDt);  // and back: the piston sits on the edge
    EXPECT_EQ(g.holding(), !on) << on;
    if (!on) continue;
    g.update(p, true, counts(p, -0.5f), 0.0f, kDt);  // across the target: clear of the edge
    EXPECT_TRUE(g.holding());
    g.update(p, true, counts(p, 1.5f), 0.0f, kDt);  // a lurch out is no step across an edge
    g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
    EXPECT_TRUE(g.holding());
  }
}

TEST(ProductSmcCountEdge, TheSameFromAboveTheTarget) {
  c::EndgameParams<float> p;
  p.edge_cross = true;
  c::Endgame<float> g;
  g.update(p, true, counts(p, -5.0f), 0.0f, kDt);
  g.update(p, true, counts(p, -0.5f), 0.0f, kDt);
  ASSERT_TRUE(g.holding());
  g.update(p, true, counts(p, -1.5f), 0.0f, kDt);
  g.update(p, true, counts(p, -0.5f), 0.0f, kDt);
  EXPECT_FALSE(g.holding());
  g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
  EXPECT_TRUE(g.holding());
}

TEST(ProductSmcCountEdge, TheAbsoluteTransducersHoldReadingHasNoSuchEdge) {
  c::EndgameParams<float> p;
  p.edge_cross = true;
  p.reading_offset_counts = 0.0f;  // rounding: the reading's middle is the reading
  c::Endgame<float> g;
  g.update(p, true, counts(p, 4.0f), 0.0f, kDt);
  g.update(p, true, 0.0f, 0.0f, kDt);
  ASSERT_TRUE(g.holding());
  g.update(p, true, counts(p, 1.0f), 0.0f, kDt);  // within hold_exit
  ASSERT_TRUE(g.holding());
  g.update(p, true, counts(p, 2.0f), 0.0f, kDt);  // out, from a reading that is no hold reading
  EXPECT_FALSE(g.holding());
  // Back one count, still running in: held where it is predicted to stop (stop_lead), as
  // without the part.
  const float v = counts(p, 1.0f) / p.stop_lead_s;
  g.update(p, true, counts(p, 1.0f), v, kDt);
  EXPECT_TRUE(g.holding());
  float edge = 1.0f;
  EXPECT_FALSE(c::band_edge_step(0.0f, counts(p, 1.0f), p.count_m, p.hold_enter_counts, edge));
  EXPECT_EQ(edge, 0.0f);
  EXPECT_TRUE(c::band_edge_step(counts(p, 0.5f), counts(p, 1.5f), p.count_m, 0.5f, edge));
  EXPECT_NEAR(edge, 1.0f, 1e-3f);
}

// A piston parked on an edge three counts short: the reading dithers between two counts, and
// each step towards the target reads as a burst of speed towards it. Within toggle_time of
// the step away, that is no breakaway: the creep keeps the force it has built.
TEST(ProductSmcCountEdge, AReadingBackOnTheCountItLeftKeepsTheCreep) {
  const float burst_m_s = 0.01e-3f / kDt;  // one count in a tick
  float creep_after[2] = {0.0f, 0.0f};
  for (const float toggle_time_s : {0.0f, 0.05f}) {
    c::EndgameParams<float> p;
    p.toggle_time_s = toggle_time_s;
    c::Endgame<float> g;
    for (int i = 0; i < 10; ++i) g.update(p, true, counts(p, 3.5f), 0.0f, kDt);
    g.update(p, true, counts(p, 2.5f), burst_m_s, kDt);  // the first step: a move towards
    EXPECT_EQ(g.creep(), 0.0f);
    for (int i = 0; i < 10; ++i) g.update(p, true, counts(p, 2.5f), 0.0f, kDt);
    g.update(p, true, counts(p, 3.5f), -burst_m_s, kDt);  // back over the edge
    for (int i = 0; i < 5; ++i) g.update(p, true, counts(p, 3.5f), 0.0f, kDt);
    const float built = g.creep();
    ASSERT_GT(built, 0.0f);
    g.update(p, true, counts(p, 2.5f), burst_m_s, kDt);  // and towards again, 12 ms later
    creep_after[toggle_time_s > 0.0f ? 1 : 0] = g.creep();
    EXPECT_FALSE(g.holding());
  }
  EXPECT_EQ(creep_after[0], 0.0f);  // off: taken back as for a breakaway
  EXPECT_GT(creep_after[1], 0.0f);  // kept (and grown by a tick)
}

// With a 1 um transducer (a count in a tick slower than the rest speed) the reading's dither
// is the creep itself: every step towards the target is a move, as without the part.
TEST(ProductSmcCountEdge, WithA1umCountEveryStepTowardsTheTargetIsAMove) {
  c::EndgameParams<float> p;
  p.count_m = 1e-6f;
  const float burst_m_s = 2.0f * p.rest_speed_m_s;  // as the filter reads a creep's steps
  c::Endgame<float> g;
  for (int i = 0; i < 10; ++i) g.update(p, true, counts(p, 2.5f), 0.0f, kDt);
  g.update(p, true, counts(p, 3.5f), -burst_m_s, kDt);
  for (int i = 0; i < 5; ++i) g.update(p, true, counts(p, 3.5f), 0.0f, kDt);
  ASSERT_GT(g.creep(), 0.0f);
  g.update(p, true, counts(p, 2.5f), burst_m_s, kDt);
  EXPECT_EQ(g.creep(), 0.0f);
}

// The same step towards the target long after the step away is a move: the creep is taken
// back.
TEST(ProductSmcCountEdge, AStepBackAfterTheToggleTimeIsAMove) {
  const float burst_m_s = 0.01e-3f / kDt;
  c::EndgameParams<float> p;
  c::Endgame<float> g;
  for (int i = 0; i < 10; ++i) g.update(p, true, counts(p, 2.5f), 0.0f, kDt);
  g.update(p, true, counts(p, 3.5f), -burst_m_s, kDt);
  const int ticks = static_cast<int>(p.toggle_time_s / kDt) + 5;
  for (int i = 0; i < ticks; ++i) g.update(p, true, counts(p, 3.5f), 0.0f, kDt);
  ASSERT_GT(g.creep(), 0.0f);
  g.update(p, true, counts(p, 2.5f), burst_m_s, kDt);
  EXPECT_EQ(g.creep(), 0.0f);
}

TEST(ProductSmcCountEdge, NoBreakawayBrakeWhileCrossingFromTheEdge) {
  c::EndgameParams<float> p;
  p.edge_cross = true;
  const float moving = 2.5f * p.rest_speed_m_s;  // a count's step in the speed estimate
  for (const bool unbraked : {false, true}) {
    p.edge_cross_unbraked = unbraked;
    c::Endgame<float> g;
    g.update(p, true, counts(p, 5.0f), 0.0f, kDt);
    g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
    g.update(p, true, counts(p, 1.5f), 0.0f, kDt);
    g.update(p, true, counts(p, 0.5f), moving, kDt);  // back off the edge, still crossing
    ASSERT_FALSE(g.holding());
    EXPECT_EQ(g.braking(), !unbraked) << unbraked;
    c::Endgame<float> plain;  // no edge: the brake as before
    plain.update(p, true, counts(p, 5.0f), moving, kDt);
    EXPECT_TRUE(plain.braking());
  }
}

TEST(ProductSmcCountEdge, TheEdgeLapsesAfterItsTime) {
  c::EndgameParams<float> p;
  p.edge_cross = true;
  p.edge_cross_time_s = 0.01f;
  c::Endgame<float> g;
  g.update(p, true, counts(p, 5.0f), 0.0f, kDt);
  g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
  g.update(p, true, counts(p, 1.5f), 0.0f, kDt);
  for (int i = 0; i < 4; ++i) {
    g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
    EXPECT_FALSE(g.holding()) << i;
  }
  for (int i = 0; i < 3; ++i) g.update(p, true, counts(p, 0.5f), 0.0f, kDt);
  EXPECT_TRUE(g.holding());
}

}  // namespace
