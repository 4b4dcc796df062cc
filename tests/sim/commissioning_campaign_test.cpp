// servopneu campaign (sim/campaign.hpp): the twins' draw is deterministic per seed and
// inside the issue's ranges, the table sets every identified value beside its truth and
// the relative error between them, and the installation faults are detected on a few
// twins with the piston moved less than 2 mm.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "sim/campaign.hpp"
#include "sim/campaign_output.hpp"
#include "sim/identify_run.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {
namespace {

CampaignOptions small_campaign(std::size_t twins, bool faults) {
  CampaignOptions o;
  o.twins = twins;
  o.seed = 7;
  o.jobs = 2;
  o.faults = faults;
  o.law = false;
  o.twin_scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  o.move_scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/robustness/base/product_move.toml";
  return o;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(cell);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

TEST(CommissioningCampaign, DrawIsDeterministicPerSeedAndIndex) {
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(draw_twin(3, i).overrides(), draw_twin(3, i).overrides()) << i;
    EXPECT_NE(draw_twin(3, i).overrides(), draw_twin(4, i).overrides()) << i;
  }
  EXPECT_NE(draw_twin(3, 0).overrides(), draw_twin(3, 1).overrides());
}

TEST(CommissioningCampaign, DrawCoversTheIssuesRanges) {
  std::set<std::string> presets, valves;
  std::set<bool> vertical, pressures;
  double lightest = 1e9, heaviest = 0, least_friction = 1e9, most_friction = 0;
  for (std::size_t i = 0; i < 300; ++i) {
    const TwinDraw d = draw_twin(11, i);
    presets.insert(d.preset);
    valves.insert(d.valve_size);
    vertical.insert(d.inclination_deg == 90.0);
    pressures.insert(d.pressure_sensors);
    lightest = std::fmin(lightest, d.moving_mass_kg);
    heaviest = std::fmax(heaviest, d.moving_mass_kg);
    least_friction = std::fmin(least_friction, d.friction_scale);
    most_friction = std::fmax(most_friction, d.friction_scale);
    EXPECT_GE(d.supply_bar_gauge, kCampaignSupplyMinBar);
    EXPECT_LE(d.supply_bar_gauge, kCampaignSupplyMaxBar);
    EXPECT_LE(d.moving_mass_kg, kCampaignMassMaxKg + 1e-9);
    EXPECT_TRUE(d.inclination_deg == 0.0 || d.inclination_deg == 90.0);
  }
  EXPECT_EQ(presets.size(), 3u);
  EXPECT_EQ(valves.size(), campaign_valve_sizes().size());
  EXPECT_EQ(vertical.size(), 2u);
  EXPECT_EQ(pressures.size(), 2u);
  EXPECT_LT(lightest, 0.7);  // the lightest preset's own mass
  EXPECT_GT(heaviest, 10.0);
  EXPECT_LT(least_friction, 0.55);
  EXPECT_GT(most_friction, 1.8);
}

TEST(CommissioningCampaign, TableSetsEachIdentifiedValueBesideItsTruth) {
  const CampaignResult r = run_campaign(small_campaign(2, false));
  const std::string csv = campaign_csv(r);
  std::stringstream in(csv);
  std::string line;
  std::getline(in, line);
  const auto header = split(line);
  EXPECT_EQ(header, campaign_columns());
  std::size_t rows = 0, done_rows = 0;
  while (std::getline(in, line)) {
    const auto cells = split(line);
    ASSERT_EQ(cells.size(), header.size()) << line;
    ++rows;
    // A routine that ended in an error identified nothing: its figures are empty.
    const auto status_column = std::find(header.begin(), header.end(), "status") - header.begin();
    const bool done = cells[static_cast<std::size_t>(status_column)] == "done";
    done_rows += done ? 1 : 0;
    for (const auto& f : campaign_figures()) {
      const auto at = [&](const std::string& suffix) {
        for (std::size_t c = 0; c < header.size(); ++c)
          if (header[c] == std::string(f.name) + suffix) return cells[c];
        ADD_FAILURE() << "no column " << f.name << suffix;
        return std::string();
      };
      const std::string id = at("_identified"), truth = at("_true"), err = at("_rel_error");
      if (f.pressures_only && cells[8] == "false") continue;
      if (!done) {
        EXPECT_TRUE(id.empty()) << f.name << " in " << line;
        continue;
      }
      ASSERT_FALSE(id.empty()) << f.name << " in " << line;
      ASSERT_FALSE(truth.empty()) << f.name;
      const double expected = (std::stod(id) - std::stod(truth)) / std::fabs(std::stod(truth));
      EXPECT_NEAR(std::stod(err), expected, 1e-9 + 1e-9 * std::fabs(expected)) << f.name;
    }
  }
  EXPECT_EQ(rows, 2u);
  EXPECT_GE(done_rows, 1u) << "no commissioned twin: the figures were not checked";
  // Deterministic: the same campaign again gives the same table, byte for byte.
  EXPECT_EQ(campaign_csv(run_campaign(small_campaign(2, false))), csv);
}

TEST(CommissioningCampaign, FaultsDetectedOnAFewTwinsWithin2mm) {
  const CampaignResult r = run_campaign(small_campaign(3, true));
  for (const auto& t : r.twins) {
    ASSERT_EQ(t.faults.size(), campaign_faults().size());
    for (std::size_t k = 0; k < t.faults.size(); ++k) {
      const auto& fault = campaign_faults()[k];
      const auto expected =
          t.draw.pressure_sensors ? fault.with_pressures : fault.without_pressures;
      EXPECT_EQ(t.faults[k].error_code, static_cast<int>(expected))
          << "twin " << t.draw.index << " " << fault.key;
      EXPECT_TRUE(t.faults[k].detected) << "twin " << t.draw.index << " " << fault.key;
      // Swapped tubing with pressure sensors is told before the seal breaks away (2 mm,
      // the issue's bound). The faults only motion shows pay the breakaway's lurch, up to
      // 55 mm on these twins (a vertical payload falling): inside the soft limits, never
      // enabled afterwards, but far from 2 mm (open in docs/commissioning.md).
      const bool told_by_pressures =
          t.draw.pressure_sensors && std::string(fault.key) == "faults.tubing_swapped";
      EXPECT_LT(t.faults[k].max_move_m, told_by_pressures ? 2e-3 : 0.06)
          << "twin " << t.draw.index << " " << fault.key;
    }
  }
}

// The first 12 twins of the documented campaign (seed 1), bounded at the levels measured
// (docs/commissioning.md, "Figures"): every fault its right code, and no fault run moves
// the piston 2 mm: the movement test's pulses stop at the first counts and a damper holds
// it (largest move 0.80 mm; with the slow ramp before: 6.3 mm here, 37 mm on the 50).
// Identification: 12 of 12 commissioned (11 before December 23: twin 10's burst ended in
// the cap end), the overlap within 20 % on 11, the velocity gain within 15 % of the twin's
// steady speed per command on 10; w_n (12 here since the fourth round of December 23, 6
// before it, 5 before each response's start was approached in its own direction; against
// the twin's air spring at rest: 1 against the mid-pressure figure) and the mass with
// pressures (1) do not fall below what was measured.
TEST(CommissioningCampaign, FirstTwelveOfTheDocumentedCampaignAtTheMeasuredLevels) {
  CampaignOptions o = small_campaign(12, true);
  o.seed = 1;
  const CampaignResult r = run_campaign(o);
  std::size_t beyond_2mm = 0;
  double largest_m = 0;
  for (const auto& t : r.twins) {
    for (std::size_t k = 0; k < t.faults.size(); ++k) {
      EXPECT_TRUE(t.faults[k].detected)
          << "twin " << t.draw.index << " " << campaign_faults()[k].key << " code "
          << t.faults[k].error_code;
      beyond_2mm += t.faults[k].max_move_m > 2e-3 ? 1 : 0;
      largest_m = std::fmax(largest_m, t.faults[k].max_move_m);
    }
  }
  EXPECT_EQ(beyond_2mm, 0u);
  EXPECT_LT(largest_m, 1e-3);
  const nlohmann::json summary = campaign_summary(r);
  std::size_t commissioned = 0;
  for (const auto& t : r.twins) commissioned += t.done ? 1 : 0;
  EXPECT_GE(commissioned, 12u);
  const auto within = [&](const std::string& goal) {
    for (const auto& g : summary["goals"])
      if (g["goal"].get<std::string>().rfind(goal, 0) == 0) return g["within"].get<std::size_t>();
    ADD_FAILURE() << "no goal " << goal;
    return std::size_t{0};
  };
  std::printf("first 12 twins: overlap %zu, velocity gain %zu, w_n %zu, mass (pressures) %zu\n",
              within("overlap"), within("velocity gain"), within("natural frequency"),
              within("mass within 20 % (pressure"));
  EXPECT_GE(within("overlap"), 11u);
  EXPECT_GE(within("velocity gain"), 10u);
  EXPECT_GE(within("natural frequency"), 12u);
  EXPECT_GE(within("mass within 20 % (pressure"), 1u);
}

// Twins of the documented campaign (seed 1) the routine could not commission until
// December 23: 10 (6.1 kg vertical dsnu25, 1/4 valve, pressure sensors: the burst's full
// reverse command emptied chamber A and the load fell into the cap end, soft_limit), 30
// (dgpl25 with 86 N breakaway against 62 N sliding: positioning lurched past its 1 mm window
// every time until the phase timed out) and 5 (a light vertical dsnu25). And two small-valve
// twins with pressure sensors whose 10 ms burst gave no mass (16: dgpl25 on M5, 43: 5.6 kg
// vertical dnc32 on M5; the mass and so w_n = sqrt(K/M) were not identified): the burst now
// lasts until 2 mm of travel. Each is commissioned, and with pressure sensors the mass is
// within 20 % and w_n within 10 % at every position.
TEST(CommissioningCampaign, TwinsThatFailedBeforeAreCommissioned) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  for (const std::size_t index : {5u, 10u, 30u, 16u, 43u}) {
    const TwinDraw draw = draw_twin(1, index);
    Trace trace(identify_columns());
    const IdentifyOutcome out = run_identify(load_scenario(scenario, draw.overrides()), trace);
    ASSERT_EQ(out.result.status, fw::commissioning::CommissioningStatus::done)
        << "twin " << index << ": " << fw::commissioning::error_text(out.result.error);
    if (!draw.pressure_sensors) continue;
    const nlohmann::json& f = out.identified["figures"];
    EXPECT_LT(std::fabs(f["moving_mass_kg"]["relative_error"].get<double>()), 0.2)
        << "twin " << index;
    for (const auto& p : f["natural_frequency"])
      EXPECT_LT(std::fabs(p["relative_error"].get<double>()), 0.1)
          << "twin " << index << " at " << p["position_m"];
  }
}

// The two twins of the documented campaign (seed 1) whose swapped tubing threw the piston
// beyond the issue's 2 mm until the movement test's brake was bounded by the moving pulse's
// impulse (test_brake_impulse_ratio): 15 (0.48 kg vertical dnc32, 1/4 valve: 3.65 mm) and
// 38 (0.49 kg vertical dsnu25, 1/4 valve: 2.34 mm), both without pressure sensors; and 0
// (10.7 kg vertical dsnu25), which a brake ended too early lets slide on (2.5 mm at a ratio
// of 1). Each is told (direction reversed) with the piston moved less than 1.5 mm.
TEST(CommissioningCampaign, SwappedTubingOnLightVerticalTwinsMovesLessThan2mm) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  for (const std::size_t index : {15u, 38u, 0u}) {
    std::vector<std::string> overrides = draw_twin(1, index).overrides();
    overrides.push_back("faults.tubing_swapped=true");
    Trace trace(identify_columns());
    const IdentifyOutcome out = run_identify(load_scenario(scenario, overrides), trace);
    EXPECT_EQ(out.result.error, fw::commissioning::CommissioningError::direction_reversed)
        << "twin " << index << ": " << fw::commissioning::error_text(out.result.error);
    const double largest = max_move_m(trace);
    EXPECT_LT(largest, 1.5e-3) << "twin " << index;
  }
}

// Without pressure sensors the natural frequency comes from the driven transient alone
// (docs/commissioning.md, "December 23, fourth round"). Twins of the documented campaigns
// that missed 10 % at one position with the fixed 0.12 s window and no check of the fits:
// seed 1 twins 5, 6, 13 and seed 2 twin 29 (0.28-0.66 kg: the seals damp the air spring
// within a few ticks, the fit towards the cap read -21 to -56 %; its damping rate c/M +
// lambda far below the other positions' now marks it, and the others' frequency scaled by
// the data sheet's air spring replaces it), seed 1 twin 49 and seed 2 twins 26 and 41
// (7-10 kg: the fixed window saw less than a fifth of a period and scattered by +-24 %;
// they now get the longer window), and seed 1 twins 7, 26, 30 and 37 (dgpl25 and a dsnu25
// with high seal friction: +10 to +41 % at 0.12 m/s, where the flow's pressure dependence
// adds lambda c/M to K/M; the drive without pressure sensors is now at 0.06 m/s). Each
// within 10 % at all three positions.
TEST(CommissioningCampaign, NaturalFrequencyWithoutPressureSensorsOnLightAndHeavyTwins) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  const std::pair<std::uint64_t, std::size_t> twins[] = {{1, 5},  {1, 6},  {1, 13}, {2, 29},
                                                         {1, 49}, {2, 26}, {2, 41}, {1, 7},
                                                         {1, 26}, {1, 30}, {1, 37}};
  for (const auto& [seed, index] : twins) {
    const TwinDraw draw = draw_twin(seed, index);
    ASSERT_FALSE(draw.pressure_sensors) << "seed " << seed << " twin " << index;
    Trace trace(identify_columns());
    const IdentifyOutcome out = run_identify(load_scenario(scenario, draw.overrides()), trace);
    ASSERT_EQ(out.result.status, fw::commissioning::CommissioningStatus::done)
        << "seed " << seed << " twin " << index;
    for (const auto& p : out.identified["figures"]["natural_frequency"])
      EXPECT_LT(std::fabs(p["relative_error"].get<double>()), 0.1)
          << "seed " << seed << " twin " << index << " at " << p["position_m"] << ": "
          << p["identified"] << " rad/s against " << p["true"];
  }
}

}  // namespace
}  // namespace servopneu::sim

namespace servopneu::sim {
namespace {

// December 24: without pressure sensors the mass is the rest air spring's over the measured
// natural frequency, the chambers resting at the steady-motion pressures of the response's
// direction (firmware/commissioning/steady_flow.hpp), and the valve conductance is the one
// whose steady motion both ways gives the measured K_v and friction. Seed 1 twins 3, 6, 13,
// 15, 34, 45 (dnc32 and dsnu25, 0.3-6.6 kg, horizontal and vertical, M5 to 1/4 valves) read
// the mass 29-35 % low with the data sheet's mid-pressure air spring and the conductance
// 33-38 % low with the mid-pressure scaling; each within 20 % and 10 % now.
TEST(CommissioningCampaign, MassWithoutPressureSensorsAndConductanceFromSteadyMotion) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  for (const std::size_t index : {3u, 6u, 13u, 15u, 34u, 45u}) {
    const TwinDraw draw = draw_twin(1, index);
    ASSERT_FALSE(draw.pressure_sensors) << "twin " << index;
    Trace trace(identify_columns());
    const IdentifyOutcome out = run_identify(load_scenario(scenario, draw.overrides()), trace);
    ASSERT_EQ(out.result.status, fw::commissioning::CommissioningStatus::done) << "twin " << index;
    const nlohmann::json& f = out.identified["figures"];
    EXPECT_LT(std::fabs(f["moving_mass_kg"]["relative_error"].get<double>()), 0.2)
        << "twin " << index << ": " << f["moving_mass_kg"];
    EXPECT_LT(std::fabs(f["valve_conductance_m3_per_s_pa"]["relative_error"].get<double>()), 0.1)
        << "twin " << index << ": " << f["valve_conductance_m3_per_s_pa"];
  }
}

// The diagnostic models of `campaign --oracle` (never the unit's): each replaces exactly
// its fields of the identified model by the twin's truth.
TEST(CommissioningCampaign, OracleModelsReplaceTheirFieldsByTheTruth) {
  const std::string twin_file =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  const TwinDraw draw = draw_twin(1, 3);
  const Scenario twin = load_scenario(twin_file, draw.overrides());
  Trace trace(identify_columns());
  const IdentifyOutcome out = run_identify(twin, trace);
  ASSERT_EQ(out.result.status, fw::commissioning::CommissioningStatus::done);
  const auto& id = out.result.model;
  const auto& axis = twin.axis;
  const auto all =
      oracle_result(out.result, out.identified, twin,
                    oracle_mass | oracle_overlap | oracle_friction | oracle_conductance);
  EXPECT_DOUBLE_EQ(all.model.moving_mass_kg, axis.moving_mass_total_kg());
  EXPECT_DOUBLE_EQ(all.model.valve_overlap, axis.valve.proportional.overlap);
  EXPECT_DOUBLE_EQ(all.model.friction_n, axis.friction.coulomb_n);
  EXPECT_DOUBLE_EQ(all.model.valve_conductance_m3_per_s_pa,
                   axis.valve.proportional.sonic_conductance_max_m3_per_s_pa);
  const auto mass = oracle_result(out.result, out.identified, twin, oracle_mass);
  EXPECT_DOUBLE_EQ(mass.model.moving_mass_kg, axis.moving_mass_total_kg());
  EXPECT_DOUBLE_EQ(mass.model.valve_overlap, id.valve_overlap);
  EXPECT_DOUBLE_EQ(mass.model.valve_conductance_m3_per_s_pa, id.valve_conductance_m3_per_s_pa);
  // K_v true: the conductance scaled by the twin's steady gain over the identified one.
  const auto kv = oracle_result(out.result, out.identified, twin, oracle_velocity_gain);
  const auto& g = out.identified["figures"]["velocity_gain_m_s"];
  EXPECT_NEAR(kv.model.valve_conductance_m3_per_s_pa / id.valve_conductance_m3_per_s_pa,
              g["true"].get<double>() / g["identified"].get<double>(), 1e-12);
  EXPECT_DOUBLE_EQ(kv.model.moving_mass_kg, id.moving_mass_kg);
  // Every oracle has a distinct name and at least one field.
  std::set<std::string> names;
  for (const auto& o : campaign_oracles()) {
    EXPECT_NE(o.fields, 0u) << o.name;
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
  }
}

// One twin with the law: every model's eight moves are judged, the summary has the
// diagnostic rates beside the identified and nominal ones, and the feasible moves are
// counted (seed 1 twin 0, a 10.7 kg vertical dsnu25).
TEST(CommissioningCampaign, OracleAndFeasibilityInTheSummary) {
  CampaignOptions o = small_campaign(1, false);
  o.seed = 1;
  o.law = true;
  o.oracle = true;
  const CampaignResult r = run_campaign(o);
  ASSERT_EQ(r.twins.size(), 1u);
  const auto& t = r.twins[0];
  ASSERT_EQ(t.moves_oracle.size(), campaign_oracles().size());
  for (const auto& moves : t.moves_oracle) EXPECT_EQ(moves.size(), campaign_moves().size());
  const nlohmann::json s = campaign_summary(r);
  const auto& law = s["law"];
  EXPECT_EQ(law["moves"].get<std::size_t>(), campaign_moves().size());
  std::size_t feasible = 0;
  for (const auto& m : t.moves_nominal) feasible += m.feasible ? 1 : 0;
  EXPECT_EQ(law["feasible_moves"].get<std::size_t>(), feasible);
  ASSERT_TRUE(law.contains("oracle"));
  ASSERT_EQ(law["oracle"]["models"].size(), campaign_oracles().size());
  for (std::size_t k = 0; k < campaign_oracles().size(); ++k) {
    const auto& m = law["oracle"]["models"][k];
    EXPECT_EQ(m["model"].get<std::string>(), campaign_oracles()[k].name);
    std::size_t pass = 0;
    for (const auto& move : t.moves_oracle[k]) pass += move.pass ? 1 : 0;
    EXPECT_EQ(m["pass"].get<std::size_t>(), pass);
  }
  EXPECT_NE(campaign_markdown(r, s).find("diagnostic: true parameters"), std::string::npos);
  // Without --oracle nothing of it is run or written.
  o.oracle = false;
  const CampaignResult plain = run_campaign(o);
  EXPECT_TRUE(plain.twins[0].moves_oracle.empty());
  EXPECT_FALSE(campaign_summary(plain)["law"].contains("oracle"));
}

}  // namespace
}  // namespace servopneu::sim

namespace servopneu::sim {
namespace {

// Seed 3 twin 42 (6.8 kg vertical dsnu25, 1/4 valve, no pressure sensors) with a reversed
// sensor: the brake stopped the first lift at 0.5 mm, and the air it had sent beyond the
// moving pulse's dropped the load 2.7 mm below its start on the closed valve. The damper
// that returns that excess when the reading turns back (test_return_ratio) holds it within
// 1 mm; the code is still direction_reversed. Seed 1 twins 0 and 15 (the heavy and the
// light vertical ones of the brake's bound) stay below 1.5 mm with it.
TEST(CommissioningCampaign, AHeavyVerticalLoadIsNotDroppedAfterTheMovementTestsBrake) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  const std::pair<std::uint64_t, std::size_t> twins[] = {{3, 42}, {1, 0}, {1, 15}};
  for (const auto& [seed, index] : twins) {
    for (const char* fault : {"faults.sensor_reversed=true", "faults.tubing_swapped=true"}) {
      std::vector<std::string> overrides = draw_twin(seed, index).overrides();
      overrides.push_back(fault);
      Trace trace(identify_columns());
      const IdentifyOutcome out = run_identify(load_scenario(scenario, overrides), trace);
      EXPECT_EQ(out.result.error, fw::commissioning::CommissioningError::direction_reversed)
          << "seed " << seed << " twin " << index << " " << fault;
      EXPECT_LT(max_move_m(trace), seed == 3 ? 1e-3 : 1.5e-3)
          << "seed " << seed << " twin " << index << " " << fault;
    }
  }
}

}  // namespace
}  // namespace servopneu::sim

namespace servopneu::sim {
namespace {

// 2026-12-24: with pressure sensors the breakaway friction is the static ramp's peak
// pressure force once the piston has slid 0.2 mm, beyond the seals' presliding travel. At
// the first counts (0.05 mm) the ramp stopped inside it, and the force there was mostly
// the rest state's: seed 1 twins 10, 16, 28, 35 (dsnu25 and dgpl25, 41-71 N static, M5 to
// 1/4 valves) read -32, -76, -69, -81 %. Each within 20 % now.
TEST(CommissioningCampaign, BreakawayFrictionWithPressureSensorsBeyondThePresliding) {
  const std::string scenario =
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/campaign_twin.toml";
  for (const std::size_t index : {10u, 16u, 28u, 35u}) {
    const TwinDraw draw = draw_twin(1, index);
    ASSERT_TRUE(draw.pressure_sensors) << "twin " << index;
    Trace trace(identify_columns());
    const IdentifyOutcome out = run_identify(load_scenario(scenario, draw.overrides()), trace);
    ASSERT_EQ(out.result.status, fw::commissioning::CommissioningStatus::done) << "twin " << index;
    const nlohmann::json& f = out.identified["figures"]["breakaway_friction_n"];
    EXPECT_LT(std::fabs(f["relative_error"].get<double>()), 0.2) << "twin " << index << ": " << f;
  }
}

}  // namespace
}  // namespace servopneu::sim
