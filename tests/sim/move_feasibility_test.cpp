// The sweep's feasibility label (sim/move_feasibility.hpp): a point is infeasible only when
// the supply, the areas, the load and the seal friction leave no force to make or keep the
// move; figures for the dsnu25 (bore 25, rod 10 mm: A_a 491 mm^2, A_b 412 mm^2; F_c 18 N,
// F_s 25 N) with the spring relaxed at 100 mm.
#include "sim/move_feasibility.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace servopneu::sim {
namespace {

MoveFeasibility judged(double from_mm, double to_mm, std::vector<std::string> extra) {
  std::vector<std::string> o = {
      "demand.kind=\"jerk_limited\"", "demand.from_mm=" + std::to_string(from_mm),
      "demand.to_mm=" + std::to_string(to_mm), "axis.spring_rest_position_m=0.1"};
  o.insert(o.end(), extra.begin(), extra.end());
  return move_feasibility(default_closed_loop_scenario(o));
}

TEST(MoveFeasibility, TheSpringAtFourBarStallsTheRetractionShortOfFiveMillimetres) {
  // At 5 mm the spring pushes 190 N towards +x; chamber B gives 4 bar * 412 mm^2 = 165 N.
  const MoveFeasibility f =
      judged(30, 5, {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000"});
  EXPECT_FALSE(f.feasible);
  EXPECT_NEAR(f.needed_n, 190.0 + 18.0, 0.5);
  EXPECT_NEAR(f.available_n, 4e5 * 4.123e-4, 0.5);
  EXPECT_NE(f.reason.find("towards -x"), std::string::npos) << f.reason;
}

TEST(MoveFeasibility, CoulombFrictionDecidesAMoveTheStaticLoadAloneWouldAllow) {
  // 30 -> 20 mm: 160 N of spring plus 18 N of friction against 165 N: infeasible, though the
  // load alone (160 N) is within the supply; 30 -> 29 mm (142 + 18 = 160 N) is feasible.
  EXPECT_FALSE(
      judged(30, 20, {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000"}).feasible);
  EXPECT_TRUE(judged(30, 29, {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000"}).feasible);
  // Without friction the same 30 -> 20 mm move can be made.
  EXPECT_TRUE(
      judged(30, 20,
             {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000", "friction.model=\"none\""})
          .feasible);
}

TEST(MoveFeasibility, AMoveWithinThePreSlidingSwingNeedsNoSliding) {
  // 5.2 kg vertical with the spring at 170 mm: 191 N down, 196 N up from chamber A; sliding
  // up needs 209 N, but one count (10 um) is within the bristles' 50 um swing plus the band.
  const std::vector<std::string> heavy = {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000",
                                          "axis.payload_kg=5", "axis.inclination_deg=90"};
  EXPECT_TRUE(judged(170, 170.01, heavy).feasible);
  EXPECT_FALSE(judged(170, 171, heavy).feasible);
}

TEST(MoveFeasibility, ALoadBeyondTheSupplyAndStaticFrictionCannotBeHeld) {
  // Moving down with the load is possible, holding 10.2 kg + 190 N of spring at 195 mm on
  // 196 N + 25 N is not.
  const MoveFeasibility f = judged(196, 195,
                                   {"supply.pressure_bar_gauge=4", "axis.spring_n_per_m=2000",
                                    "axis.payload_kg=10", "axis.inclination_deg=90"});
  EXPECT_FALSE(f.feasible);
  EXPECT_NE(f.reason.find("static friction"), std::string::npos) << f.reason;
  // The nominal axis at 6 bar makes every move.
  EXPECT_TRUE(judged(100, 150, {}).feasible);
  EXPECT_TRUE(judged(150, 100, {}).feasible);
}

}  // namespace
}  // namespace servopneu::sim
