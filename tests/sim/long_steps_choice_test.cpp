// integrator.long_steps: "auto" (the default) takes the fast mode's long steps only where no
// controller closes the loop (an open-loop run), so that no outcome of a run with a
// controller already recorded changes; true and false force it.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_table.hpp"

namespace servopneu::sim {
namespace {

constexpr const char* kOpenLoop = "[input]\nduration_s = 0.5\n";
constexpr const char* kClosedLoop = "[run]\nduration_s = 0.3\n[demand]\nto_mm = 120\n";

Scenario load(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return scenario_from_table("test.toml", toml::parse(text), overrides);
}

TEST(LongStepsChoice, AutoTakesLongStepsOnlyWithoutAControllerInTheLoop) {
  const Scenario open = load(kOpenLoop);
  EXPECT_FALSE(open.closed_loop);
  EXPECT_EQ(open.long_steps, LongStepsChoice::automatic);
  EXPECT_TRUE(takes_long_steps(open, false));
  // What identification, the campaign or the Python Twin build from an open-loop file:
  // their own controller reads the twin, so the fixed steps.
  EXPECT_FALSE(takes_long_steps(open, true));
  EXPECT_FALSE(open.axis.integrator.long_steps);

  const Scenario closed = load(kClosedLoop);
  EXPECT_TRUE(closed.closed_loop);
  EXPECT_FALSE(closed.axis.integrator.long_steps);
  // The built-in closed loop (servopneu serve) too.
  EXPECT_FALSE(default_closed_loop_scenario().axis.integrator.long_steps);
}

TEST(LongStepsChoice, TrueAndFalseForceItEitherWay) {
  EXPECT_TRUE(load(kClosedLoop, {"integrator.long_steps=true"}).axis.integrator.long_steps);
  EXPECT_TRUE(load(kOpenLoop, {"integrator.long_steps=true"}).axis.integrator.long_steps);
  EXPECT_TRUE(
      default_closed_loop_scenario({"integrator.long_steps=true"}).axis.integrator.long_steps);
  const Scenario off = load(kOpenLoop, {"integrator.long_steps=false"});
  EXPECT_FALSE(takes_long_steps(off, false));
  EXPECT_FALSE(off.axis.integrator.long_steps);
  EXPECT_TRUE(takes_long_steps(load(kOpenLoop, {"integrator.long_steps=auto"}), false));
}

TEST(LongStepsChoice, FileTakesTomlBooleansAndTheWordAuto) {
  EXPECT_TRUE(load(std::string(kClosedLoop) + "[integrator]\nlong_steps = true\n")
                  .axis.integrator.long_steps);
  EXPECT_FALSE(
      takes_long_steps(load(std::string(kOpenLoop) + "[integrator]\nlong_steps = false\n"), false));
  EXPECT_TRUE(takes_long_steps(
      load(std::string(kOpenLoop) + "[integrator]\nlong_steps = \"auto\"\n"), false));
  try {
    load(std::string(kOpenLoop) + "[integrator]\nlong_steps = \"sometimes\"\n");
    FAIL() << "an unknown choice was accepted";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("integrator.long_steps"), std::string::npos) << m;
    EXPECT_NE(m.find("one of auto, true, false"), std::string::npos) << m;
  }
  try {
    load(std::string(kOpenLoop) + "[integrator]\nlong_steps = 1\n");
    FAIL() << "a number was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("wrong type"), std::string::npos) << e.what();
  }
}

// The run's summary says what the choice came to and that long steps were really taken.
TEST(LongStepsChoice, SummaryReportsTheStepsTakenInEachKindOfRun) {
  const RunResult open = run_scenario(load(kOpenLoop));
  EXPECT_TRUE(open.summary["run"]["long_steps"].get<bool>());
  EXPECT_GT(open.summary["run"]["long_steps_taken"].get<long>(), 100);
  EXPECT_EQ(open.summary["parameters"]["integrator"]["long_steps"], "auto");

  const RunResult closed = run_scenario(load(kClosedLoop));
  EXPECT_FALSE(closed.summary["run"]["long_steps"].get<bool>());
  EXPECT_EQ(closed.summary["run"]["long_steps_taken"].get<long>(), 0);

  const RunResult forced_off = run_scenario(load(kOpenLoop, {"integrator.long_steps=false"}));
  EXPECT_FALSE(forced_off.summary["run"]["long_steps"].get<bool>());
  EXPECT_EQ(forced_off.summary["run"]["long_steps_taken"].get<long>(), 0);
  const RunResult forced_on = run_scenario(load(kClosedLoop, {"integrator.long_steps=true"}));
  EXPECT_TRUE(forced_on.summary["run"]["long_steps"].get<bool>());
}

}  // namespace
}  // namespace servopneu::sim
