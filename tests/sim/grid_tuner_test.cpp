// Tuning over a grid of cases (sim/grid_tuner.*, sim/robust_cost.*): the robust cost's
// terms, a short seeded tune on a two-case grid (bit-exact whatever the threads, never
// worse than the initial values, tuned.toml reproducing its runs) and the refusals.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "sim/grid_tuner.hpp"
#include "sim/scenario_error.hpp"
#include "sim/toml_file.hpp"

namespace servopneu::sim {
namespace {

namespace fs = std::filesystem;

const std::string kTiny = std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/tuning/tiny.toml";

SweepRun passing_run(double settling_s) {
  return {{{"final_error_counts", 0.0},
           {"overshoot_mm", 0.1},
           {"settled", true},
           {"settling_time_s", settling_s}},
          "",
          false};
}

TEST(RobustCost, CaseCostAddsSettlingErrorAndOvershoot) {
  EXPECT_DOUBLE_EQ(case_cost_s(passing_run(0.3), 1.0), 0.3 + 0.1 * kOvershootCost_s_per_mm);
  SweepRun off{{{"final_error_counts", -21.0},
                {"overshoot_mm", 0.0},
                {"settled", false},
                {"settling_time_s", nullptr}},
               "final error -21 counts; not settled",
               false};
  EXPECT_DOUBLE_EQ(case_cost_s(off, 1.4), 1.4 + 20 * kCountCost_s);
  off.metrics["final_error_counts"] = 1e6;  // capped: one hopeless case stays comparable
  off.metrics["overshoot_mm"] = 1e3;
  EXPECT_DOUBLE_EQ(case_cost_s(off, 1.4), 1.4 + 2 * kTermCap_s);
  const SweepRun error{nullptr, "run failed: diverged", true};
  EXPECT_DOUBLE_EQ(case_cost_s(error, 1.4), 1.4 + kRunErrorExtra_s);
  EXPECT_GT(case_cost_s(error, 1.4), case_cost_s(off, 1.4));
}

TEST(RobustCost, MeanPlusQuantilePlusFailedFraction) {
  SweepResult result;
  for (double t : {0.1, 0.2, 0.3, 0.4}) {
    SweepPoint p;
    p.scenario.run.duration_s = 1.1;
    p.scenario.demand.at_s = 0.1;
    result.points.push_back(p);
    result.runs.push_back(passing_run(t));
    result.runs.back().metrics["overshoot_mm"] = 0.0;
  }
  result.runs[3].failure = "not settled";
  RobustCostOptions o;
  o.quantile_percent = 100;  // the worst
  o.quantile_weight = 2;
  o.fail_weight_s = 4;
  const RobustCost c = robust_cost(result, o);
  EXPECT_DOUBLE_EQ(c.mean_s, 0.25);
  EXPECT_DOUBLE_EQ(c.quantile_s, 0.4);
  EXPECT_DOUBLE_EQ(c.fail_fraction, 0.25);
  EXPECT_DOUBLE_EQ(c.cost_s, 0.25 + 2 * 0.4 + 4 * 0.25);
  EXPECT_EQ(c.passed, 3u);
  EXPECT_EQ(robust_cost_check(o), "");
  o.quantile_percent = 101;
  EXPECT_NE(robust_cost_check(o), "");
}

GridTuneOptions short_tune(unsigned jobs) {
  GridTuneOptions o;
  o.ga.population = 6;
  o.ga.generations = 2;
  o.ga.seed = 3;
  o.jobs = jobs;
  return o;
}

TEST(GridTuner, SeededTuneIsBitExactForAnyThreadsAndNeverWorse) {
  const TuneCases cases = load_tune_cases(kTiny, {});
  ASSERT_EQ(cases.points.size(), 2u);
  const auto parameters =
      parse_tuned_parameters({"controller.pid.kp=2:30", "controller.pid.kd=0:0.6"}, cases);
  EXPECT_FLOAT_EQ(static_cast<float>(parameters[0].initial), 6.5f);
  const GridTuneResult one = tune_on_cases(cases, parameters, short_tune(1));
  const GridTuneResult two = tune_on_cases(cases, parameters, short_tune(2));
  EXPECT_EQ(one.ga.best, two.ga.best);  // exact equality of doubles, on purpose
  EXPECT_EQ(one.ga.best_cost_history, two.ga.best_cost_history);
  EXPECT_EQ(one.ga.mean_cost_history, two.ga.mean_cost_history);
  EXPECT_EQ(one.tuned_cost.case_costs_s, two.tuned_cost.case_costs_s);
  // The initial values are in the first population: the tuned ones are never worse.
  EXPECT_LE(one.tuned_cost.cost_s, one.initial_cost.cost_s);
  EXPECT_EQ(one.tuned_cost.cost_s, one.ga.best_cost);
  EXPECT_EQ(one.runs, (one.ga.evaluations + 2) * 2);
  GridTuneOptions other = short_tune(1);
  other.ga.seed = 4;
  EXPECT_NE(tune_on_cases(cases, parameters, other).ga.best, one.ga.best);

  // tuned.toml with the grid's cases runs exactly what the tuner judged.
  const fs::path dir =
      fs::temp_directory_path() / ("grid_tuner_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "tuned.toml") << tuned_scenario_toml(cases, parameters, one.ga.best, "# t\n");
  std::ofstream(dir / "tuned_grid.toml") << tuned_grid_toml(cases.grid, "tuned.toml");
  const Grid grid = load_grid((dir / "tuned_grid.toml").string());
  const SweepResult again = run_sweep(grid, expand_grid(grid), 1);
  EXPECT_EQ(robust_cost(again, {}).case_costs_s, one.tuned_cost.case_costs_s);
  fs::remove_all(dir);
}

// What a Dask worker computes for a candidate (candidate_cost from the base scenario's
// text) is the local tuner's cost, and a tune whose generations go through such an
// evaluator (as servopneu.tune's Dask client does) gives the local tune's result.
TEST(GridTuner, ACandidateCostFromTheBaseTextIsTheLocalCost) {
  const TuneCases cases = load_tune_cases(kTiny, {});
  const auto parameters =
      parse_tuned_parameters({"controller.pid.kp=2:30", "controller.pid.kd=0:0.6"}, cases);
  std::ifstream in(cases.grid.base_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const toml::table base = parse_toml_text(text, cases.grid.base_path, "scenario");
  const std::vector<double> values{12.0, 0.3};
  EXPECT_EQ(candidate_cost(cases.grid.base_path, base,
                           candidate_overrides(cases, parameters, values), {}, 2),
            robust_cost(run_cases(cases, parameters, values, 1), {}).cost_s);

  const GridTuneResult local = tune_on_cases(cases, parameters, short_tune(2));
  GridTuneOptions remote = short_tune(1);
  std::size_t batches = 0;
  remote.evaluate = [&](const std::vector<std::vector<double>>& candidates) {
    ++batches;
    std::vector<double> costs;
    for (const auto& x : candidates)
      costs.push_back(candidate_cost(cases.grid.base_path, base,
                                     candidate_overrides(cases, parameters, x), {}, 1));
    return costs;
  };
  const GridTuneResult distributed = tune_on_cases(cases, parameters, remote);
  EXPECT_EQ(batches, 3u);  // generation 0 and two more, each in one call
  EXPECT_EQ(distributed.ga.best, local.ga.best);
  EXPECT_EQ(distributed.ga.best_cost_history, local.ga.best_cost_history);
  EXPECT_EQ(distributed.ga.mean_cost_history, local.ga.mean_cost_history);
  EXPECT_EQ(distributed.tuned_cost.case_costs_s, local.tuned_cost.case_costs_s);
}

std::string refusal(const std::string& param, const TuneCases& cases) {
  try {
    parse_tuned_parameters({param}, cases);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(GridTuner, RefusesBadParametersNamingTheKeyAndWhatIsAllowed) {
  const TuneCases cases = load_tune_cases(kTiny, {});
  EXPECT_NE(refusal("controller.pid.kq=1:2", cases).find("unknown key 'controller.pid.kq'"),
            std::string::npos);
  EXPECT_NE(refusal("controller.pid.kq=1:2", cases).find("controller.pid.kp"), std::string::npos);
  const std::string outside = refusal("controller.pid.u_max=0:2", cases);
  EXPECT_NE(outside.find("allowed range"), std::string::npos) << outside;
  EXPECT_NE(outside.find("[-1, 1]"), std::string::npos) << outside;
  EXPECT_NE(refusal("controller.pid.kp=3:3", cases).find("must be smaller than MAX"),
            std::string::npos);
  EXPECT_NE(refusal("controller.pid.kp=3", cases).find("section.key=MIN:MAX"), std::string::npos);
  EXPECT_NE(refusal("controller.pid.kp=a:3", cases).find("must be numbers"), std::string::npos);
  EXPECT_NE(refusal("run.duration_s=0.5:1", cases).find("sweeps run.duration_s"),
            std::string::npos);
  EXPECT_NE(refusal("controller.law=0:1", cases).find("only real-valued"), std::string::npos);
  EXPECT_THROW(parse_tuned_parameters({"controller.pid.kp=1:2", "controller.pid.kp=3:4"}, cases),
               ScenarioError);
  EXPECT_EQ(refusal("controller.pid.kp=1:2", cases), "");
}

// A key the cases' law never reads (the tiny grid runs pid): refused before any
// generation, naming the key, the law and the cases; a pid gain passes the probe.
TEST(GridTuner, RefusesAParameterTheLawDoesNotRead) {
  const TuneCases cases = load_tune_cases(kTiny, {});
  const auto other_law = parse_tuned_parameters({"controller.smc.surface.lambda=5:50"}, cases);
  try {
    check_parameters_act(cases, other_law, 1);
    ADD_FAILURE() << "a key of the sliding mode law was accepted for a pid tune";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--param controller.smc.surface.lambda=5.0:50.0"), std::string::npos)
        << what;
    EXPECT_NE(what.find("no effect on any of the 2 cases"), std::string::npos) << what;
    EXPECT_NE(what.find("pid"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(
      check_parameters_act(cases, parse_tuned_parameters({"controller.pid.kp=1:40"}, cases), 1));
}

TEST(GridTuner, RefusesAGridWithoutCases) {
  const fs::path dir =
      fs::temp_directory_path() / ("grid_tuner_empty_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path grid = dir / "empty.toml";
  std::ofstream(grid) << "[sweep]\nbase = \"" << SERVOPNEU_SOURCE_DIR
                      << "/scenarios/robustness/base/step.toml\"\n[grid]\n";
  try {
    load_tune_cases(grid.string(), {});
    ADD_FAILURE() << "an empty grid was accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find(grid.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no [grid] keys"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace servopneu::sim
