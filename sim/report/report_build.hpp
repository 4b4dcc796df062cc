#pragma once
// `servopneu report` as a library call: check every input first (scenarios, claims, grids),
// then run, write the runs, the sweeps and index.html.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/report/report_page.hpp"

namespace servopneu::sim::report {

struct ReportOptions {
  std::string scenario_dir;
  std::string out_dir;
  unsigned jobs = 0;               // 0 = all cores
  std::vector<std::string> grids;  // sweeps to run and summarize
  std::string compare_grid;        // every law on this grid (law_comparison.hpp); empty = none
};

struct PreparedReport {
  ReportData data;
  std::vector<std::pair<Grid, std::vector<SweepPoint>>> grids;
  std::optional<PreparedLawComparison> compare;
};

// Loads and checks everything; throws ScenarioError (nothing has run or been written).
PreparedReport prepare_report(const ReportOptions& options);

struct ReportFigures {
  std::size_t experiments = 0;
  double experiments_s = 0;
  std::size_t sweep_runs = 0;
  double sweeps_s = 0;
  std::size_t compare_runs = 0;  // the law comparison's runs (every row)
  double compare_s = 0;
  double total_s = 0;  // runs, files and the page
};

using ProgressFactory = std::function<Progress(const std::string& label)>;

// Runs, then writes out_dir/runs/<name>/, out_dir/sweeps/<grid>/, out_dir/comparison.csv,
// out_dir/claims.json, out_dir/law_comparison.csv with out_dir/law_comparison/<row>/ (runs.csv
// and summary.json of each law's row) when a comparison grid is given, and out_dir/index.html (the
// page last, so a finished page means finished files).
ReportFigures build_report(PreparedReport& report, const ReportOptions& options,
                           const ProgressFactory& progress = {});

// The claims as judged: id, text, verdict and the measured evidence, for scripts and CI.
nlohmann::json claims_json(const ReportData& data);

// One row per closed-loop experiment: name, law, move, sensor, the metrics, pass.
std::string comparison_csv(const ReportData& data);

}  // namespace servopneu::sim::report
