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
