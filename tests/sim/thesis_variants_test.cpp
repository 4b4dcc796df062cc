// The documented variants of the two thesis parts that do not work as literal reproductions
// on the twin, each against its literal form on the move where the difference shows
// (scenarios/thesis/, docs/control.md): the acceleration correction's release_at_rest and
// the pulse-number modification's outside_s_p region.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

const std::string kThesis = SERVOPNEU_SOURCE_DIR "/scenarios/thesis/";

nlohmann::json metrics_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return run_scenario(load_scenario(kThesis + file, overrides)).summary["metrics"];
}

std::string trace_of(const std::string& file, const std::vector<std::string>& overrides = {}) {
  return run_scenario(load_scenario(kThesis + file, overrides)).trace.to_csv();
}

// A 0.1 mm step with fig. 17/18's law: the literal correction overshoots, stops a few counts
// past the target with -s_a < s < 0 and e'' = 0, and holds u = 0 there for good; with
// release_at_rest the reaching law brings it back within one count.
TEST(ThesisVariants, ReleaseAtRestBringsBackAPistonTheLiteralCorrectionParks) {
  const std::vector<std::string> small_step = {"demand.to_mm=100.1"};
  const auto literal = metrics_of("fig17_18.toml", small_step);
  const auto variant = metrics_of("fig17_18_release_at_rest.toml", small_step);
  EXPECT_GT(std::abs(literal["final_error_counts"].get<double>()), 1.0) << literal.dump();
  EXPECT_LE(std::abs(variant["final_error_counts"].get<double>()), 1.0) << variant.dump();
  EXPECT_TRUE(variant["settled"].get<bool>()) << variant.dump();
}

// The literal PNM never acts on fig. 9/10's move (the trajectory stays inside the 0.17 m
// layer: the traces with and without it are the same); in its outside_s_p region it does.
TEST(ThesisVariants, PnmActsOnFig9And10OnlyInItsOwnRegion) {
  const std::string without = trace_of("fig9_10_no_pnm.toml");
  EXPECT_EQ(trace_of("fig9_10.toml"), without);
  EXPECT_NE(trace_of("fig9_10_pnm_region.toml"), without);
}

}  // namespace
}  // namespace servopneu::sim
