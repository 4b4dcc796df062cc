// The product law's roll-off of the speed loop at a stiff air spring (smc_schedule.hpp,
// rolloff_factor), closed-loop on the twin: an unloaded dnc32 at 7 bar moved 30 -> 20 mm,
// towards its cap end, where the air spring's w_n rises to about 210 rad/s. Without the
// roll-off the speed loop rings there at 40-45 Hz; with it the move ends on its count and
// holds still.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

RunResult near_cap_move(const std::string& rolloff) {
  const std::vector<std::string> overrides{"controller.law=\"product_smc\"",
                                           "axis.preset=\"dnc32\"",
                                           "supply.pressure_bar_gauge=7",
                                           "demand.from_mm=30",
                                           "demand.to_mm=20",
                                           "controller.product_smc.schedule.rolloff=" + rolloff};
  return run_closed_loop(load_scenario(
      SERVOPNEU_SOURCE_DIR "/scenarios/robustness/base/product_move.toml", overrides));
}

TEST(ProductSmcRolloff, AnUnloadedAxisMovedTowardsItsCapEndEndsOnItsCountAndHoldsStill) {
  const RunResult run = near_cap_move("150");
  const auto& m = run.summary["metrics"];
  EXPECT_EQ(run.summary["unit"]["error_code"].get<int>(), 0);
  EXPECT_LE(std::abs(m["final_error_counts"].get<double>()), 1.0);
  EXPECT_LE(m["hold_peak_to_peak_mm"].get<double>(), 0.01 + 1e-9);
  EXPECT_TRUE(m["settled"].get<bool>());
}

TEST(ProductSmcRolloff, WithoutItTheSameMoveRings) {
  // What the test above guards against, so that it keeps meaning something: the full gains
  // on this axis ring by millimetres.
  const RunResult run = near_cap_move("0");
  EXPECT_GT(run.summary["metrics"]["hold_peak_to_peak_mm"].get<double>(), 1.0);
}

}  // namespace
}  // namespace servopneu::sim
