// Sweeps: grid files, their expansion into checked points, parallel runs in a fixed order,
// the pass criterion and percentiles.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <thread>

#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim {
namespace {

namespace fs = std::filesystem;

class SweepFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("sweep_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    write("base.toml",
          "[axis]\npreset = \"dsnu25\"\n[controller]\nlaw = \"pid\"\n"
          "[demand]\nfrom_mm = 100\nto_mm = 120\nat_s = 0.05\n[run]\nduration_s = 0.3\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    return path.string();
  }

  // The message of the ScenarioError that loading and expanding the grid throws.
  std::string refusal(const std::string& grid_text) {
    const std::string path = write("grid.toml", grid_text);
    try {
      expand_grid(load_grid(path));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the grid was accepted:\n" << grid_text;
    return {};
  }

  fs::path dir_;
};

std::string law_of(const Scenario& s) {
  return scenario_to_json(s)["controller"]["law"].get<std::string>();
}

TEST_F(SweepFiles, ExpandsTheCartesianProductRowMajorInFileOrder) {
  const auto grid = load_grid(write("grid.toml",
                                    "[sweep]\nbase = \"base.toml\"\nlaw = \"smc_fig12\"\n"
                                    "[grid]\n\"demand.from_mm\" = [10, 50.5]\n"
                                    "step_mm = [0.05, 100]\n"
                                    "\"axis.preset\" = [\"dsnu25\", \"dnc32\", \"dgpl25\"]\n"));
  ASSERT_EQ(grid.axes.size(), 3u);
  EXPECT_EQ(grid.axes[0].key, "demand.from_mm");  // file order, not toml++'s sorted order
  EXPECT_EQ(grid.axes[1].key, "step_mm");
  EXPECT_EQ(grid.axes[2].key, "axis.preset");
  EXPECT_EQ(grid.base_path, (dir_ / "base.toml").lexically_normal().string());
  const auto points = expand_grid(grid);
  ASSERT_EQ(points.size(), 12u);
  for (std::size_t i = 0; i < points.size(); ++i) EXPECT_EQ(points[i].index, i);
  // The last key varies fastest.
  EXPECT_EQ(display_value(points[0].values[2]), "dsnu25");
  EXPECT_EQ(display_value(points[1].values[2]), "dnc32");
  EXPECT_EQ(display_value(points[3].values[1]), "100");
  EXPECT_EQ(display_value(points[6].values[0]), "50.5");
  // step_mm sets the target from the point's own start.
  EXPECT_NEAR(points[0].scenario.demand.from_m, 0.010, 1e-12);
  EXPECT_NEAR(points[0].scenario.demand.to_m, 0.01005, 1e-12);
  EXPECT_NEAR(points[11].scenario.demand.to_m, 0.1505, 1e-12);
  EXPECT_EQ(points[11].scenario.axis.preset, "dgpl25");
  EXPECT_NEAR(points[11].scenario.axis.cylinder.stroke_m, 0.450, 1e-12);
  for (const auto& p : points) EXPECT_EQ(law_of(p.scenario), "smc_fig12");
}

TEST_F(SweepFiles, StepWithoutASweptStartUsesTheBaseStartAndNestedTablesNameKeys) {
  const auto points =
      expand_grid(load_grid(write("grid.toml",
                                  "[sweep]\nbase = \"base.toml\"\n[grid]\nstep_mm = [-20, 5]\n"
                                  "[grid.axis]\npayload_kg = [0, 2.5]\n")));
  ASSERT_EQ(points.size(), 4u);
  EXPECT_NEAR(points[0].scenario.demand.to_m, 0.080, 1e-12);
  EXPECT_NEAR(points[3].scenario.demand.to_m, 0.105, 1e-12);
  EXPECT_NEAR(points[3].scenario.axis.load.payload_kg, 2.5, 1e-12);
  EXPECT_EQ(law_of(points[0].scenario), "pid");  // no [sweep] law: the base's law
}

TEST_F(SweepFiles, UnknownKeyNamesGridFileLineAndKeyWithHints) {
  const std::string message =
      refusal("[sweep]\nbase = \"base.toml\"\n[grid]\n\"axis.payload_kgs\" = [1]\n");
  EXPECT_NE(message.find((dir_ / "grid.toml").string() + ":4"), std::string::npos) << message;
  EXPECT_NE(message.find("unknown key 'axis.payload_kgs'"), std::string::npos) << message;
  EXPECT_NE(message.find("axis.payload_kg"), std::string::npos) << message;
}

TEST_F(SweepFiles, BadValueNamesGridFileLineKeyAndWhatIsAllowed) {
  const std::string message = refusal(
      "[sweep]\nbase = \"base.toml\"\n[grid]\n\"axis.payload_kg\" = [0, 2]\n"
      "\"supply.pressure_bar_gauge\" = [4, -7]\n");
  EXPECT_NE(message.find((dir_ / "grid.toml").string() + ":5"), std::string::npos) << message;
  EXPECT_NE(message.find("supply.pressure_bar_gauge = -7"), std::string::npos) << message;
  EXPECT_NE(message.find("out of range"), std::string::npos) << message;
  EXPECT_EQ(message.find("--set"), std::string::npos) << message;

  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\n[grid]\n\"sensor.kind\" = [\"laser\"]\n")
                .find("one of incremental"),
            std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\nlaw = \"magic\"\n[grid]\n\"run.seed\" = [1]\n")
                .find("[sweep] law"),
            std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\n[grid]\nstep_mm = [\"big\"]\n").find("step_mm"),
            std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\n[grid]\n\"axis.payload_kg\" = []\n")
                .find("non-empty array"),
            std::string::npos);
}

TEST_F(SweepFiles, BadCombinationNamesThePointAndItsValues) {
  // 150 mm + 100 mm leaves the 200 mm stroke of the dsnu25; each value alone is fine.
  const std::string message = refusal(
      "[sweep]\nbase = \"base.toml\"\n[grid]\n\"demand.from_mm\" = [10, 150]\nstep_mm = [1, "
      "100]\n");
  EXPECT_NE(message.find("point 4 of 4"), std::string::npos) << message;
  EXPECT_NE(message.find("demand.from_mm = 150, step_mm = 100"), std::string::npos) << message;
  EXPECT_NE(message.find("within the stroke"), std::string::npos) << message;
}

TEST_F(SweepFiles, StructuralErrors) {
  EXPECT_NE(refusal("[grid]\n\"run.seed\" = [1]\n").find("base"), std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"nowhere.toml\"\n[grid]\n\"run.seed\" = [1]\n")
                .find("nowhere.toml"),
            std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\n[grids]\n").find("unknown 'grids'"),
            std::string::npos);
  EXPECT_NE(refusal("[sweep]\nbase = \"base.toml\"\nlaws = \"pid\"\n").find("unknown key 'laws'"),
            std::string::npos);
  EXPECT_NE(
      refusal("[sweep]\nbase = \"base.toml\"\n[grid]\nstep_mm = [1]\n\"demand.to_mm\" = [2]\n")
          .find("both set the target"),
      std::string::npos);
  write("open.toml", "[input]\nduration_s = 0.1\n");
  EXPECT_NE(
      refusal("[sweep]\nbase = \"open.toml\"\n[grid]\n\"run.seed\" = [1]\n").find("open loop"),
      std::string::npos);
}

TEST(RunInParallel, EveryIndexOnceAndTheLowestFailureRethrown) {
  constexpr std::size_t kCount = 200;
  std::vector<std::atomic<int>> calls(kCount);
  std::size_t last_done = 0;
  run_in_parallel(
      kCount, 4,
      [&](std::size_t i) {
        // Uneven work so that threads finish out of order.
        std::this_thread::sleep_for(std::chrono::microseconds((i * 7919) % 300));
        ++calls[i];
      },
      [&](std::size_t done, std::size_t total) {
        EXPECT_EQ(done, last_done + 1);
        EXPECT_EQ(total, kCount);
        last_done = done;
      });
  for (const auto& c : calls) EXPECT_EQ(c.load(), 1);
  EXPECT_EQ(last_done, kCount);

  for (int attempt = 0; attempt < 5; ++attempt) {
    try {
      run_in_parallel(kCount, 4, [](std::size_t i) {
        std::this_thread::sleep_for(std::chrono::microseconds((kCount - i) * 5));
        if (i == 37 || i == 150) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 37");
    }
  }
}

TEST_F(SweepFiles, OutputsAreTheSameWhateverTheNumberOfThreads) {
  const auto grid =
      load_grid(write("grid.toml",
                      "[sweep]\nbase = \"base.toml\"\n[grid]\n\"axis.payload_kg\" = [0, 3]\n"
                      "step_mm = [-10, 0.5, 10]\n"));
  const auto points = expand_grid(grid);
  const auto one = run_sweep(grid, points, 1);
  const auto three = run_sweep(grid, points, 3);
  ASSERT_EQ(one.runs.size(), 6u);
  EXPECT_EQ(sweep_csv(one), sweep_csv(three));
  auto a = sweep_summary(one), b = sweep_summary(three);
  for (auto* s : {&a, &b})
    for (const char* volatile_key : {"wall_s", "jobs", "runs_per_s"}) s->erase(volatile_key);
  EXPECT_EQ(a, b);

  const std::string csv = sweep_csv(one);
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header.rfind("index,axis.payload_kg,step_mm,demand.to_mm,final_error_mm,", 0), 0u)
      << header;
  EXPECT_NE(header.find(",pass,failure"), std::string::npos);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 7);
  // The row of point 5 (payload 3, step 10) states the target it ran to.
  EXPECT_NE(csv.find("\n5,3,10,110,"), std::string::npos) << csv;
  for (const auto& run : one.runs) EXPECT_FALSE(run.run_error) << run.failure;
}

TEST(PassCriterion, NamesEveryReasonForFailing) {
  nlohmann::json m = {{"final_error_counts", -1.0}, {"overshoot_mm", 0.49}, {"settled", true}};
  EXPECT_EQ(failure_reason(m), "");
  m["final_error_counts"] = 2.0;
  m["overshoot_mm"] = 0.5;
  m["settled"] = false;
  const std::string reason = failure_reason(m);
  EXPECT_NE(reason.find("final error 2 counts"), std::string::npos) << reason;
  EXPECT_NE(reason.find("overshoot 0.5 mm"), std::string::npos) << reason;
  EXPECT_NE(reason.find("not settled"), std::string::npos) << reason;
  EXPECT_EQ(failure_reason(nlohmann::json()), "no positioning metrics");
}

TEST(Percentile, InterpolatesBetweenClosestRanks) {
  const std::vector<double> v = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(*percentile(v, 50), 2.5);
  EXPECT_DOUBLE_EQ(*percentile(v, 90), 3.7);
  EXPECT_DOUBLE_EQ(*percentile(v, 95), 3.85);
  EXPECT_DOUBLE_EQ(*percentile(v, 100), 4);
  EXPECT_DOUBLE_EQ(*percentile(v, 0), 1);
  EXPECT_DOUBLE_EQ(*percentile({7}, 95), 7);
  EXPECT_FALSE(percentile({}, 50).has_value());
  // A run that never settled (infinite time) pushes the upper percentiles to infinity.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(*percentile({0.1, 0.2, 0.3, inf}, 50), 0.25);
  EXPECT_TRUE(std::isinf(*percentile({0.1, 0.2, 0.3, inf}, 90)));
}

}  // namespace
}  // namespace servopneu::sim
