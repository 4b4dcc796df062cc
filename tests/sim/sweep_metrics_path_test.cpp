// A sweep point computes only its metrics (closed_loop_metrics: the columns the metrics
// read, no summary); they must be those of the full run (run_closed_loop's
// summary["metrics"]) bit for bit, or the sweep's runs.csv would change with the path.
#include <gtest/gtest.h>

#include <string>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim {
namespace {

void expect_same_metrics(const std::string& file, const std::vector<std::string>& overrides) {
  const Scenario scenario =
      load_scenario(std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/" + file, overrides);
  const nlohmann::json full = run_closed_loop(scenario).summary["metrics"];
  const nlohmann::json fast = closed_loop_metrics(scenario);
  ASSERT_TRUE(full.is_object()) << file;
  // dump() writes each double in its shortest round-trip form: equal text is equal bits.
  EXPECT_EQ(full.dump(), fast.dump()) << file;
  const SweepRun point = run_sweep_point(scenario);
  EXPECT_EQ(point.metrics.dump(), full.dump()) << file;
  EXPECT_EQ(point.failure, failure_reason(full)) << file;
}

TEST(SweepMetricsPath, EqualsTheFullRunsMetricsBitForBit) {
  expect_same_metrics("thesis/fig9_10.toml", {});
  expect_same_metrics("robustness/base/step.toml", {"axis.payload_kg=2.0"});
  expect_same_metrics("robustness/base/product_move.toml", {});
  expect_same_metrics("robustness/base/onoff_move.toml", {});
  // A jerk-limited profile: the metrics read the demand's speed and acceleration columns.
  expect_same_metrics("robustness/base/step.toml", {"demand.kind=\"jerk_limited\""});
}

}  // namespace
}  // namespace servopneu::sim
