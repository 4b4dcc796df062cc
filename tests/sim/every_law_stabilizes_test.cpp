// Every control law of the firmware, closed-loop on the dsnu25 twin, on the thesis's 50 mm
// step (100 -> 150 mm, 1 kg): it must stabilize the axis, i.e. no fault, no end-stop
// contact, and a bounded hold phase near the target. How accurate each law is, is what
// the experiments measure and the report shows; this test only says that none runs away.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::sim {
namespace {

using fw::control::LawKind;

class EveryLaw : public ::testing::TestWithParam<std::size_t> {};

TEST_P(EveryLaw, StabilizesTheDsnu25OnA50mmStep) {
  // Every law, and the sliding mode law in every configuration (thesis figure).
  const fw::control::LawChoice choice = fw::control::law_choice(GetParam());
  const LawKind law = choice.kind;
  std::vector<std::string> overrides{
      std::string("controller.law=") + fw::control::choice_name(choice),
      "axis.payload_kg=1",
      "demand.from_mm=100",
      "demand.to_mm=150",
      "demand.at_s=0.1",
      "run.duration_s=1.5"};
  if (law == LawKind::adaptive_str) {
    // With its compiled-in defaults the self-tuning regulator does not stabilize this axis
    // (docs/control.md); the axis-specific tuning of scenarios/thesis/adaptive.toml does.
    const Scenario tuned = load_scenario(SERVOPNEU_SOURCE_DIR "/scenarios/thesis/adaptive.toml");
    const auto effective = scenario_to_json(tuned)["controller"];
    for (const char* key : {"prior_gain", "prior_tau", "position_time_constant",
                            "velocity_time_constant", "gain_max", "u_limit"}) {
      const std::string name = std::string("adaptive_str.") + key;
      overrides.push_back("controller." + name + "=" + effective[name].dump());
    }
  }
  const Scenario scenario = default_closed_loop_scenario(overrides);
  const RunResult run = run_closed_loop(scenario);
  const auto x = run.trace.column("x_m");
  const auto& m = run.summary["metrics"];

  EXPECT_EQ(run.summary["unit"]["error_code"].get<int>(), 0);
  EXPECT_GT(*std::min_element(x.begin(), x.end()), 0.001) << "touched the cap-end stop";
  EXPECT_LT(*std::max_element(x.begin(), x.end()), 0.199) << "touched the rod-end stop";
  // Switching laws chatter by design (the thesis's reason for boundary layers): a bounded
  // limit cycle around the target is their stability; every other law comes to rest.
  const bool switching = law == LawKind::smc && (choice.smc == fw::control::SmcConfig::classical ||
                                                 choice.smc == fw::control::SmcConfig::fig6_7);
  const double hold_bound_mm = switching ? 10.0 : 1.0;
  EXPECT_LT(m["hold_peak_to_peak_mm"].get<double>(), hold_bound_mm);
  EXPECT_LT(std::abs(m["final_error_mm"].get<double>()), switching ? 15.0 : 5.0);
}

INSTANTIATE_TEST_SUITE_P(AllLaws, EveryLaw,
                         ::testing::Range<std::size_t>(0, fw::control::kLawChoiceCount),
                         [](const ::testing::TestParamInfo<std::size_t>& param_info) {
                           return std::string(
                               fw::control::choice_name(fw::control::law_choice(param_info.param)));
                         });

}  // namespace
}  // namespace servopneu::sim
