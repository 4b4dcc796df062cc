#pragma once
// index.html of `servopneu report`: one self-contained page (inline CSS and SVG, one small
// inline script for PNG downloads, nothing fetched) with the claims judged, the comparison
// of all laws, the robustness summary and every experiment's plots; the CSVs it links lie
// beside it.
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/report/claims.hpp"
#include "sim/report/experiments.hpp"
#include "sim/report/law_comparison.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim::report {

struct SweepSection {
  std::string name;  // the folder below sweeps/ (the grid file's name)
  SweepResult result;
  nlohmann::json summary;
};

struct ReportData {
  std::string scenario_dir;
  std::vector<Experiment> experiments;
  std::optional<ClaimsFile> claims;  // none if the folder has no claims.toml
  std::vector<SweepSection> sweeps;
  std::optional<LawComparison> law_comparison;  // every law on one grid (report --compare)
  double experiments_wall_s = 0;
  double sweeps_wall_s = 0;
  unsigned jobs = 1;
};

// The experiments in the order of the claims file's experiments = [...] (the thesis's),
// then any others in name order.
std::vector<const Experiment*> thesis_order(const ReportData& data);

// The claims judged on the experiments' metrics, in file order.
std::vector<ClaimOutcome> judge_claims(const ReportData& data);

std::string render_report_page(const ReportData& data);

}  // namespace servopneu::sim::report
