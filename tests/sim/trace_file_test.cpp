// A trace streamed to disk gives the same trace.csv and summary, bit for bit, as the same
// run held in memory, and leaves nothing behind unless committed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"
#include "sim/trace_file.hpp"

namespace servopneu::sim {
namespace {

namespace fs = std::filesystem;

class TraceFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("servopneu_trace_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string read(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // The summary without the figures of the wall clock, which differ between any two runs.
  static nlohmann::json deterministic(nlohmann::json summary) {
    summary["run"].erase("wall_s");
    summary["run"].erase("real_time_factor");
    return summary;
  }

  // memory_values: the streamed trace's in-memory copy; a small one makes the figures read
  // the rows back from the file.
  void expect_same_as_in_memory(const Scenario& scenario,
                                std::size_t memory_values = TraceFile::kMemoryValues) {
    const RunResult in_memory = run_scenario(scenario);
    const fs::path path = dir_ / "trace.csv";
    TraceFile streamed(path.string(), trace_columns(scenario), memory_values);
    const nlohmann::json summary = run_scenario(scenario, streamed);
    streamed.commit();
    EXPECT_EQ(streamed.rows(), in_memory.trace.rows());
    EXPECT_TRUE(read(path) == in_memory.trace.to_csv()) << "trace.csv differs";
    EXPECT_EQ(deterministic(summary).dump(2), deterministic(in_memory.summary).dump(2));
  }

  fs::path dir_;
};

TEST_F(TraceFileTest, AnOpenLoopRunStreamsTheSameTraceAndSummary) {
  expect_same_as_in_memory(
      load_scenario(std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/open_loop/valve_pulse.toml"));
}

TEST_F(TraceFileTest, AClosedLoopRunStreamsTheSameTraceSummaryAndMetrics) {
  // Long enough for the rows to pass through the write buffer several times; once with the
  // rows kept in memory, once read back from the file beyond the first 1000 values.
  const Scenario scenario = load_scenario(
      std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/thesis/fig9_10.toml", {"run.duration_s=12"});
  expect_same_as_in_memory(scenario);
  expect_same_as_in_memory(scenario, 1000);
}

TEST_F(TraceFileTest, AnUncommittedTraceLeavesNothing) {
  {
    TraceFile trace((dir_ / "trace.csv").string(), {"t_s", "x_m"});
    for (int i = 0; i < 100'000; ++i) trace.add_row({i * 0.002, 0.1});
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

// servopneu run syncs the trace and the summary first and renames them into place last:
// a synced file is complete on disk but not yet at its path, and one that is never
// published (an error in the other file) leaves the earlier result as it was.
TEST_F(TraceFileTest, ASyncedTraceAppearsWholeOnlyWhenPublished) {
  const fs::path path = dir_ / "trace.csv";
  std::ofstream(path) << "earlier result\n";
  Trace expected({"t_s", "x_m"});
  {
    TraceFile trace(path.string(), {"t_s", "x_m"});
    for (int i = 0; i < 20'000; ++i) trace.add_row({i * 0.002, 0.1 + i * 1e-7});
    trace.sync();
    EXPECT_EQ(read(path), "earlier result\n");
  }
  EXPECT_EQ(read(path), "earlier result\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);

  TraceFile trace(path.string(), {"t_s", "x_m"});
  for (int i = 0; i < 20'000; ++i) {
    trace.add_row({i * 0.002, 0.1 + i * 1e-7});
    expected.add_row({i * 0.002, 0.1 + i * 1e-7});
  }
  trace.sync();
  EXPECT_EQ(read(path), "earlier result\n");
  trace.publish();
  EXPECT_TRUE(read(path) == expected.to_csv()) << "the published trace is not the whole trace";
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace
}  // namespace servopneu::sim
