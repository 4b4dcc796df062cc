// The scenario loader: keys, presets, overrides, and the errors a user meets.
#include <gtest/gtest.h>

#include <algorithm>

#include <filesystem>
#include <fstream>

#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::sim {
namespace {

class ScenarioFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    path_ =
        std::filesystem::temp_directory_path() /
        ("servopneu_scenario_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".toml");
    std::ofstream(path_) << text;
    return path_.string();
  }
  void TearDown() override { std::filesystem::remove(path_); }

  // The message of the ScenarioError that loading throws ("" if none).
  std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
    try {
      load_scenario(write(text), overrides);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "";
  }

  std::filesystem::path path_;
};

TEST_F(ScenarioFile, AppliesPresetThenKeysWhateverTheirOrderInTheFile) {
  const auto s = load_scenario(write(R"(
[axis]
payload_kg = 2.5
preset = "dnc32"
inclination_deg = 90
[supply]
pressure_bar_gauge = 5
[friction]
model = "karnopp"
)"));
  EXPECT_DOUBLE_EQ(s.axis.cylinder.bore_m, 0.032);  // from the preset
  EXPECT_DOUBLE_EQ(s.axis.load.payload_kg, 2.5);    // set after the preset, not undone by it
  EXPECT_DOUBLE_EQ(s.axis.load.inclination_deg, 90);
  EXPECT_DOUBLE_EQ(s.axis.gas.supply_pressure_pa, 5e5 + 1.013e5);
  EXPECT_EQ(s.axis.friction.model, plant::FrictionModel::karnopp);
}

TEST_F(ScenarioFile, RodlessPresetHasEqualAreasAndDoubleFriction) {
  const auto s = load_scenario(write("[axis]\npreset = \"dgpl25\"\n"));
  EXPECT_EQ(s.axis.cylinder.kind, plant::CylinderKind::rodless);
  EXPECT_DOUBLE_EQ(s.axis.friction.coulomb_n, 36.0);
  EXPECT_DOUBLE_EQ(s.axis.cylinder.stroke_m, 0.450);
}

TEST_F(ScenarioFile, OverridesWinOverTheFile) {
  const auto s =
      load_scenario(write("[axis]\npayload_kg = 1\n"),
                    {"axis.payload_kg=5", "sensor.kind=absolute_ssi", "axis.preset=dgpl25"});
  EXPECT_DOUBLE_EQ(s.axis.load.payload_kg, 5);
  EXPECT_EQ(s.axis.sensor.kind, plant::PositionSensorKind::absolute_ssi);
  EXPECT_EQ(s.axis.preset, "dgpl25");
}

TEST_F(ScenarioFile, ValveSizeSetsConductanceUnlessGivenExplicitly) {
  auto s = load_scenario(write("[valve]\nsize = \"MPYE-5-M5\"\n"));
  EXPECT_DOUBLE_EQ(s.axis.valve.proportional.sonic_conductance_max_m3_per_s_pa, 4.0e-9);
  s = load_scenario(write("[valve]\nsonic_conductance_m3_per_s_pa = 1e-8\nsize = \"MPYE-5-M5\"\n"));
  EXPECT_DOUBLE_EQ(s.axis.valve.proportional.sonic_conductance_max_m3_per_s_pa, 1e-8);
}

TEST_F(ScenarioFile, OpenLoopInputIsPiecewiseConstant) {
  const auto s =
      load_scenario(write("[input]\nvalve_volts = [[0, 5], [0.1, 7.5], [0.2, 5]]\n"
                          "duration_s = 0.5\n"));
  EXPECT_DOUBLE_EQ(valve_volts_at(s.input, 0.05), 5.0);
  EXPECT_DOUBLE_EQ(valve_volts_at(s.input, 0.1), 7.5);
  EXPECT_DOUBLE_EQ(valve_volts_at(s.input, 0.15), 7.5);
  EXPECT_DOUBLE_EQ(valve_volts_at(s.input, 0.3), 5.0);
  EXPECT_DOUBLE_EQ(s.run.duration_s, 0.5);
}

TEST_F(ScenarioFile, UnknownKeyNamesFileLineAndSuggestsTheRightOne) {
  const std::string e = error_of("[axis]\npreset = \"dsnu25\"\npaylod_kg = 3\n");
  EXPECT_NE(e.find(path_.string() + ":3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown key 'axis.paylod_kg'"), std::string::npos) << e;
  EXPECT_NE(e.find("axis.payload_kg"), std::string::npos) << e;
}

TEST_F(ScenarioFile, WrongTypeNamesKeyAndWhatIsAllowed) {
  const std::string e = error_of("[axis]\npayload_kg = \"heavy\"\n");
  EXPECT_NE(e.find(":2: axis.payload_kg = \"heavy\": wrong type"), std::string::npos) << e;
  EXPECT_NE(e.find("allowed: a number in [0, 50] kg"), std::string::npos) << e;
}

TEST_F(ScenarioFile, RejectsNegativeMassZeroStrokeAndSubAtmosphericSupply) {
  EXPECT_NE(error_of("[axis]\npayload_kg = -1\n").find("axis.payload_kg = -1: out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[cylinder]\nstroke_m = 0\n").find("cylinder.stroke_m = 0: out of range"),
            std::string::npos);
  const std::string e = error_of("[supply]\npressure_bar_gauge = -0.5\n");
  EXPECT_NE(e.find("supply.pressure_bar_gauge = -0.5: out of range"), std::string::npos) << e;
  EXPECT_NE(e.find("in (0, 10] bar"), std::string::npos) << e;
}

TEST_F(ScenarioFile, RejectsUnknownChoiceListingTheChoices) {
  const std::string e = error_of("[friction]\nmodel = \"dahl\"\n");
  EXPECT_NE(e.find("unknown choice; allowed: one of lugre, karnopp, none"), std::string::npos) << e;
}

TEST_F(ScenarioFile, RejectsNonFiniteNumbers) {
  EXPECT_NE(error_of("[axis]\npayload_kg = nan\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(error_of("[axis]\npayload_kg = inf\n").find("not a finite number"), std::string::npos);
}

TEST_F(ScenarioFile, RejectsBadValveProfiles) {
  EXPECT_NE(error_of("[input]\nvalve_volts = [[0, 5], [0.1, 12]]\n").find("out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[input]\nvalve_volts = [[0.2, 5], [0.1, 6]]\n").find("not decreasing"),
            std::string::npos);
  EXPECT_NE(error_of("[input]\nvalve_volts = [[0.2, 5, 1]]\n").find("[t_s, value]"),
            std::string::npos);
}

TEST_F(ScenarioFile, RejectsInconsistentGeometry) {
  const std::string e = error_of("[cylinder]\nbore_m = 0.02\nrod_m = 0.02\n");
  EXPECT_NE(e.find(":3: cylinder.rod_m must be smaller than cylinder.bore_m"), std::string::npos)
      << e;
  EXPECT_NE(error_of("[input]\nstart_position_mm = 250\n").find("within the stroke"),
            std::string::npos);
}

TEST_F(ScenarioFile, ClosedLoopSensorResolutionMustBeTheUnits) {
  const std::string e =
      error_of("[sensor]\nincremental_resolution_m = 5e-6\n[controller]\nlaw = \"pid\"\n");
  EXPECT_NE(e.find(":2: sensor.incremental_resolution_m must be the positioning unit's"),
            std::string::npos)
      << e;
  // Open loop, the twin may quantize as it likes: nothing decodes it but the readout.
  EXPECT_EQ(error_of("[sensor]\nincremental_resolution_m = 5e-6\n"), "");
}

TEST_F(ScenarioFile, SyntaxErrorNamesLineAndColumn) {
  const std::string e = error_of("[axis]\npayload_kg = = 2\n");
  EXPECT_NE(e.find(path_.string() + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("TOML syntax error"), std::string::npos) << e;
}

TEST_F(ScenarioFile, PlainTopLevelKeyIsRefused) {
  EXPECT_NE(error_of("payload_kg = 2\n").find("must be a section"), std::string::npos);
}

TEST_F(ScenarioFile, BadOverridesNameTheArgument) {
  EXPECT_NE(error_of("", {"axis.payload_kg"}).find("--set axis.payload_kg: expected"),
            std::string::npos);
  EXPECT_NE(error_of("", {"axis.mass=3"}).find("--set axis.mass=3: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("", {"axis.payload_kg=heavy"}).find("is not a value"), std::string::npos);
  EXPECT_NE(error_of("", {"axis.payload_kg=-2"}).find("out of range"), std::string::npos);
}

TEST(ScenarioLoader, MissingFileIsAClearError) {
  try {
    load_scenario("/nonexistent/servopneu.toml");
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/servopneu.toml: cannot read"),
              std::string::npos);
  }
}

// Every key reads back what it was set to through --set: the table has no write-only or
// misrouted entry. A key that acts only with some value of its selector is set together
// with that selector value (alone it is refused: tests/e2e/cli_usage_test.py).
TEST_F(ScenarioFile, EveryKeyRoundTripsThroughItsEffectiveValue) {
  const std::string file = write("");
  for (const auto& key : scenario_keys()) {
    std::vector<std::string> sets;
    if (!key.selector.empty()) {
      const KeySpec* selector = find_scenario_key(key.selector);
      ASSERT_NE(selector, nullptr) << key.path;
      const std::string& acting = key.selector_values.front();
      sets.push_back(key.selector + "=" +
                     (selector->type == KeyType::choice ? nlohmann::json(acting).dump() : acting));
    }
    auto effective = scenario_to_json(load_scenario(file, sets));
    const auto dot = key.path.find('.');
    auto& value = effective[key.path.substr(0, dot)][key.path.substr(dot + 1)];
    // null: "not set" (e.g. a fault that lasts to the end of the run); a number in range
    // must then read back as itself.
    if (value.is_null() && key.type == KeyType::number) value = std::max(key.min, 0.0) + 1.0;
    ASSERT_FALSE(value.is_null()) << key.path;
    sets.push_back(key.path + "=" + value.dump());
    EXPECT_EQ(scenario_to_json(load_scenario(file, sets)), effective) << key.path;
  }
}

}  // namespace
}  // namespace servopneu::sim
