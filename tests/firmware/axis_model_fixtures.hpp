#pragma once
// Axis models and checks the control-law tests share.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"

namespace servopneu::test {

// The nominal dsnu25 at 4 bar gauge (5.013 bar absolute), the product grid's lowest supply.
inline fw::control::PneumaticAxisModel<float> dsnu25_at_four_bar() {
  fw::control::PneumaticAxisModel<float> m;
  m.supply_pa = 5.013e5f;
  return m;
}

// The product law's command with a flow-gain scale (u_scaled) is the command without it
// (u_plain) times the scale beyond the overlap compensation, for a move in direction dir
// (+1/-1); both beyond the band where the compensation blends in.
inline void expect_scaled_beyond_overlap(float u_plain, float u_scaled, float scale, float dir,
                                         float target_m) {
  const fw::control::ProductSmcParams<float> p;
  const float overlap = p.overlap_scale * p.model.valve_overlap;
  ASSERT_GT(std::fabs(u_plain) - overlap, p.overlap_band);
  ASSERT_GT(std::fabs(u_scaled) - overlap, p.overlap_band);
  EXPECT_NEAR(u_scaled - dir * overlap, scale * (u_plain - dir * overlap), 1e-5f) << target_m;
}

}  // namespace servopneu::test
