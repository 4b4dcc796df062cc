// The unit with its second actuator on the twin's on/off valves (valve.kind = "onoff",
// controller.actuator_kind = 1): the product law's command pulsed by the multimode modulator
// reaches a 10 mm Profile Position target within one count and settles, and a
// closed loop whose unit drives another valve than the twin has is refused, naming both keys.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::sim {
namespace {

const std::string kBase =
    std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/robustness/base/onoff_move.toml";

std::string refusal(const std::vector<std::string>& overrides) {
  try {
    run_closed_loop(load_scenario(kBase, overrides));
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(OnOffClosedLoop, TheProductLawReachesTheTargetThroughValvePulses) {
  // 100 -> 110 mm on the dsnu25 carrying 10 kg (the light axis without payload ends in a
  // stick-slip limit cycle 10 counts off on this actuator: docs/onoff.md).
  const Scenario s = load_scenario(kBase, {"axis.payload_kg=10"});
  ASSERT_EQ(s.axis.valve.kind, plant::ActuatorKind::onoff);
  const RunResult run = run_closed_loop(s);
  const auto& m = run.summary["metrics"];
  // Within one count and settled at the end, less than 0.5 mm past the target on the way.
  EXPECT_LE(std::fabs(m["final_error_counts"].get<double>()), 1.0) << m.dump(1);
  EXPECT_TRUE(m["settled"].get<bool>()) << m.dump(1);
  EXPECT_LT(m["overshoot_mm"].get<double>(), 0.5) << m.dump(1);
  EXPECT_EQ(run.summary["unit"]["error_code"].get<int>(), 0);
  // The law commanded the move (the modulator turned it into the pulses that moved it).
  const auto u = run.trace.column("u");
  double max_u = 0;
  for (double x : u) max_u = std::fmax(max_u, std::fabs(x));
  EXPECT_GT(max_u, 0.1);
}

TEST(OnOffClosedLoop, AUnitForTheOtherValveIsRefusedNamingTheKeys) {
  // The twin has on/off valves, the unit drives a proportional valve.
  const std::string a = refusal({"controller.actuator_kind=0"});
  EXPECT_NE(a.find("valve.kind = \"onoff\""), std::string::npos) << a;
  EXPECT_NE(a.find("controller.actuator_kind = 0"), std::string::npos) << a;
  EXPECT_NE(a.find("set controller.actuator_kind = 1"), std::string::npos) << a;
  // The twin has the proportional valve, the unit pulses on/off valves.
  const std::string b = refusal({"valve.kind=proportional"});
  EXPECT_NE(b.find("valve.kind = \"proportional\""), std::string::npos) << b;
  EXPECT_NE(b.find("controller.actuator_kind = 1"), std::string::npos) << b;
  // A closed loop with on/off valves and no actuator key is refused as well (the default
  // unit drives the proportional valve).
  const std::string c = refusal({"controller.actuator_kind=0", "controller.onoff.period=4"});
  EXPECT_NE(c.find("controller.actuator_kind"), std::string::npos) << c;
}

}  // namespace
}  // namespace servopneu::sim
