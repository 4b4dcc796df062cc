// The commissioning through the positioning unit on the twin (controller.commission): the
// virtual PLC runs the unit's mode -1 with the CiA 402 master's commission command, then
// the scenario's move in Profile Position with the product law on the identified model.
// With swapped tubing the unit faults with its installation code and never moves.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

std::string commissioning_scenario() {
  return std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/dsnu25_pressure.toml";
}

TEST(CommissioningThroughUnit, CommissionsThenMovesOnTheIdentifiedModel) {
  const Scenario scenario = load_scenario(
      commissioning_scenario(), {"controller.commission=true", "controller.law=\"product_smc\"",
                                 "demand.to_mm=150.0", "run.duration_s=40.0"});
  const RunResult r = run_closed_loop(scenario);
  const auto& unit = r.summary["unit"];
  EXPECT_EQ(unit["commissioned"], true);
  EXPECT_EQ(unit["error_code"], 0);
  EXPECT_EQ(unit["axis_model"]["identified"], true);
  // The move after the routine reached its target.
  const auto x = r.trace.column("x_m");
  EXPECT_NEAR(x.back(), 0.150, 0.5e-3);
}

TEST(CommissioningThroughUnit, SwappedTubingFaultsAndNothingMoves) {
  const Scenario scenario = load_scenario(
      commissioning_scenario(), {"controller.commission=true", "faults.tubing_swapped=true",
                                 "demand.to_mm=150.0", "run.duration_s=8.0"});
  const RunResult r = run_closed_loop(scenario);
  const auto& unit = r.summary["unit"];
  EXPECT_EQ(unit["commissioned"], false);
  EXPECT_EQ(unit["error_code"], 0xFF01);
  const auto x = r.trace.column("x_m");
  double excursion = 0;
  for (const double xi : x) excursion = std::fmax(excursion, std::fabs(xi - x.front()));
  EXPECT_LT(excursion, 2e-3);
}

// The summary reports the model the unit scheduled on, not the scenario's rows (left at the
// firmware's defaults, the dsnu25's): on a dnc32 the data sheet's bore until commissioned.
TEST(CommissioningThroughUnit, TheSummaryReportsTheDataSheetModelUntilCommissioned) {
  const Scenario scenario = load_scenario(
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/dnc32_pressure.toml",
      {"run.duration_s=0.1"});
  const RunResult r = run_closed_loop(scenario);
  const auto& model = r.summary["unit"]["axis_model"];
  EXPECT_EQ(model["identified"], false);
  EXPECT_NEAR(model["bore_m"].get<double>(), 0.032, 1e-6);
  EXPECT_NEAR(model["supply_pa"].get<double>(), 6e5 + 101300, 1.0);
}

}  // namespace
}  // namespace servopneu::sim
