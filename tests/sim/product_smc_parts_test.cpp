// Parts of the product law closed-loop on the twin, each on the move that shows why it is
// there, and each run the other way too, so that the test keeps meaning something.
//
// The speed loop's roll-off (smc_schedule.hpp, rolloff_factor): an unloaded dnc32 at 7 bar
// moved 30 -> 20 mm, towards its cap end, where the air spring's w_n rises to about
// 210 rad/s. Without the roll-off the speed loop rings there at 40-45 Hz; with it the move
// ends on its count and holds still.
//
// The speed window (estimation/adaptive_window_speed.hpp, product_smc.speed_window): an
// unloaded dsnu25 at 4 bar moved 30 -> 31 mm. With the filter's speed the end-game reads
// every count's step of the creeping piston as a burst of 3.8 mm/s, brakes and reverses the
// valve on each (about 80 reversals a second), and the move ends 15 counts short; with the
// window's speed it creeps onto its count within 0.35 s of the profile's end and holds it
// (43 reversals a second over the run, most in the first lurch). Both with the brakes letting
// go at the rest speed (2 mm/s), as the window was measured.
//
// The brakes' own speed (smc_endgame.hpp, product_smc.endgame.brake_speed): on that move, at
// its default of 1.5 mm/s, the filter's speed lands the piston on its count too, 0.53 s after
// the profile, and holds it within 3 um.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

// The product grids' base move with the product law and these overrides.
RunResult product_move(std::vector<std::string> overrides) {
  overrides.insert(overrides.begin(), "controller.law=\"product_smc\"");
  return run_closed_loop(load_scenario(
      SERVOPNEU_SOURCE_DIR "/scenarios/robustness/base/product_move.toml", overrides));
}

// hold_counts: the hold's peak-to-peak allowed, counts of the 0.01 mm encoder.
void expect_on_its_count_and_held(const RunResult& run, double hold_counts = 1.0) {
  const auto& m = run.summary["metrics"];
  EXPECT_EQ(run.summary["unit"]["error_code"].get<int>(), 0);
  EXPECT_LE(std::abs(m["final_error_counts"].get<double>()), 1.0);
  EXPECT_LE(m["hold_peak_to_peak_mm"].get<double>(), 0.01 * hold_counts + 1e-9);
  EXPECT_TRUE(m["settled"].get<bool>());
}

RunResult near_cap_move(const std::string& rolloff) {
  return product_move({"axis.preset=\"dnc32\"", "supply.pressure_bar_gauge=7", "demand.from_mm=30",
                       "demand.to_mm=20", "controller.product_smc.schedule.rolloff=" + rolloff});
}

// extra: overrides beyond the speed window's (none: the defaults).
RunResult creeping_move(const std::string& max_ticks, std::vector<std::string> extra = {}) {
  extra.insert(extra.begin(),
               {"axis.preset=\"dsnu25\"", "supply.pressure_bar_gauge=4", "demand.from_mm=30",
                "demand.to_mm=31", "controller.product_smc.speed_window.max_ticks=" + max_ticks});
  return product_move(extra);
}

// The speed window's pair as it was measured: the brakes letting go at the rest speed, no
// stuck build and no count toggle (both on by default since; with them the filter's speed
// ends this move within a count too).
const std::vector<std::string> kAsTheSpeedWindowWasMeasured = {
    "controller.product_smc.endgame.brake_speed=0.002",
    "controller.product_smc.stuck_build.enabled=0", "controller.product_smc.endgame.toggle_time=0"};

TEST(ProductSmcRolloff, AnUnloadedAxisMovedTowardsItsCapEndEndsOnItsCountAndHoldsStill) {
  // Two counts: it lands 5.6 um above the target and drifts up at about 8 um/s as the seal
  // relaxes; when the reading steps a count, at 1.41 s, the hold brake answers the step's
  // burst in the filter's speed with one lurch of 12 um back (with the brakes letting go at
  // 2 mm/s it landed 1.9 um above and held 3 um to the run's end).
  expect_on_its_count_and_held(near_cap_move("150"), 2.0);
}

TEST(ProductSmcRolloff, WithoutItTheSameMoveRings) {
  // The full gains on this axis ring by millimetres.
  const RunResult run = near_cap_move("0");
  EXPECT_GT(run.summary["metrics"]["hold_peak_to_peak_mm"].get<double>(), 1.0);
}

TEST(ProductSmcSpeedWindow, ACreepingPistonEndsOnItsCountAndHoldsIt) {
  expect_on_its_count_and_held(creeping_move("8", kAsTheSpeedWindowWasMeasured));
}

TEST(ProductSmcSpeedWindow, WithTheFiltersSpeedTheSameMoveHuntsShort) {
  const RunResult run = creeping_move("0", kAsTheSpeedWindowWasMeasured);
  const auto& m = run.summary["metrics"];
  EXPECT_GT(std::abs(m["final_error_counts"].get<double>()), 1.0);
  EXPECT_GT(m["valve_reversals_per_s"].get<double>(), 60.0);
}

TEST(ProductSmcBrakeSpeed, AtItsDefaultTheFiltersSpeedLandsTheCreepingPiston) {
  expect_on_its_count_and_held(creeping_move("0"));
}

}  // namespace
}  // namespace servopneu::sim
