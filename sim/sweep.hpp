#pragma once
// A sweep: one base scenario run over the cartesian product of listed key values (a grid
// file, docs/experiments.md), in parallel, each run judged by one pass criterion.
// Every point is loaded through load_scenario, so a grid value meets exactly the checks a
// --set override meets; the whole grid is checked before anything runs.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"

namespace servopneu::sim {

// The grid key that is not a scenario key: the move's size, demand.to_mm = from + step.
inline constexpr const char* kStepKey = "step_mm";

// One swept key and its values, each kept as TOML value text (5, 0.05, "dsnu25").
struct GridAxis {
  std::string key;
  std::string where;  // grid file:line, for messages
  std::vector<std::string> values;
};

struct Grid {
  std::string file;
  std::string base_path;       // as resolved against the grid file's folder
  std::string law;             // [sweep] law: a shortcut for controller.law; empty = the base's
  std::vector<GridAxis> axes;  // in file order; the first key varies slowest

  std::size_t size() const;
};

// Reads a grid file. Throws ScenarioError naming the file, line and key.
Grid load_grid(const std::string& path);

struct SweepPoint {
  std::size_t index = 0;
  std::vector<std::string> values;     // one per axis, TOML value text
  std::vector<std::string> overrides;  // what load_scenario was given
  Scenario scenario;
};

// Every point of the product in a fixed order (row-major over the axes), each loaded and
// checked. Throws ScenarioError at the first bad value (naming grid file, key and value)
// or bad combination (naming the point's values).
std::vector<SweepPoint> expand_grid(const Grid& grid);

// A double as TOML value text that reads back to the same double (shortest form, "5.0"
// rather than "5", which TOML would read as an integer).
std::string number_text(double x);

// A value as a person reads it: strings without their quotes.
std::string display_value(const std::string& toml_text);

// CSV cells: a text quoted when it needs to be; a JSON value as text (null -> empty,
// numbers in the shortest form that reads back to the same double).
std::string csv_field(const std::string& text);
std::string csv_value(const nlohmann::json& value);

// The metric keys of docs/metrics.md in table order (columns of runs.csv and the report).
const std::vector<std::string>& metric_keys();

// The pass criterion of a positioning run; stated in every summary that uses it.
inline constexpr const char* kPassCriterion =
    "|final_error_counts| <= 1 and overshoot_mm < 0.5 and settled";
// Empty if the metrics pass; otherwise why not ("final error 3 counts; not settled").
std::string failure_reason(const nlohmann::json& metrics);

// Linear interpolation between closest ranks (the usual "type 7" definition), p in [0, 100].
// Infinite samples are allowed and sort last; an empty sample has no percentile.
std::optional<double> percentile(std::vector<double> samples, double p);

// Runs task(i) for every i in [0, count) on `jobs` threads (0 = all cores). progress(done,
// total) is called under a lock after each task. An exception escaping a task is rethrown
// after all threads have joined (the one of the lowest index).
using Progress = std::function<void(std::size_t done, std::size_t total)>;
void run_in_parallel(std::size_t count, unsigned jobs, const std::function<void(std::size_t)>& task,
                     const Progress& progress = {});
unsigned default_jobs();

struct SweepRun {
  nlohmann::json metrics;  // summary["metrics"]; null if the run failed
  std::string failure;     // empty = pass; the reason or the run's error otherwise
  bool run_error = false;  // the run threw (the twin diverged, the unit refused, ...)
};

struct SweepResult {
  Grid grid;
  std::vector<SweepPoint> points;
  std::vector<SweepRun> runs;  // runs[i] belongs to points[i]
  double wall_s = 0;
  unsigned jobs = 1;
};

// One point's run and verdict; a run that throws is a failed point, not a failed sweep.
// What every sweep runs per point, on local threads or on a Dask worker.
SweepRun run_sweep_point(const Scenario& scenario);

SweepResult run_sweep(const Grid& grid, std::vector<SweepPoint> points, unsigned jobs,
                      const Progress& progress = {});

// runs.csv: index, the grid values, the metrics, pass, failure; one row per point in order.
std::string sweep_csv(const SweepResult& result);
// summary.json: counts, pass rate and criterion, percentiles, pass rate per key value, the
// failing points.
nlohmann::json sweep_summary(const SweepResult& result);
// Writes dir/runs.csv and dir/summary.json atomically.
void write_sweep(const std::string& dir, const SweepResult& result);

// Progress on stderr: a bar redrawn in place on a terminal, a plain line every 10 %
// otherwise (logs stay short).
Progress stderr_progress(std::string label);

}  // namespace servopneu::sim
