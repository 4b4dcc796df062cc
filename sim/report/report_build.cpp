#include "sim/report/report_build.hpp"

#include <cctype>
#include <chrono>
#include <filesystem>
#include <set>

#include "sim/output_files.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::sim::report {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// sweeps/<grid file name>, made unique if two grids share a name.
std::string sweep_folder_name(const std::string& grid_path, std::set<std::string>& taken) {
  const std::string stem = std::filesystem::path(grid_path).stem().string();
  std::string name = stem;
  for (int k = 2; taken.contains(name); ++k) name = stem + "_" + std::to_string(k);
  taken.insert(name);
  return name;
}

// law_comparison/<row>: the row's label with every character but letters, digits, '-' and
// '_' made '_' ("product_smc, end-game off" -> "product_smc__end-game_off").
std::string row_folder_name(const std::string& label) {
  std::string out = label;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_') c = '_';
  return out;
}

}  // namespace

PreparedReport prepare_report(const ReportOptions& options) {
  PreparedReport report;
  report.data.scenario_dir = options.scenario_dir;
  report.data.experiments = load_experiments(options.scenario_dir);
  if (report.data.experiments.empty())
    throw ScenarioError(options.scenario_dir + ": no scenario files (*.toml) in the folder");
  const std::string claims = options.scenario_dir + "/" + kClaimsFile;
  if (std::filesystem::exists(claims)) report.data.claims = load_claims(claims);
  for (const auto& path : options.grids) {
    Grid grid = load_grid(path);
    auto points = expand_grid(grid);
    report.grids.emplace_back(std::move(grid), std::move(points));
  }
  if (!options.compare_grid.empty()) report.compare = prepare_law_comparison(options.compare_grid);
  report.data.jobs = options.jobs ? options.jobs : default_jobs();
  return report;
}

ReportFigures build_report(PreparedReport& report, const ReportOptions& options,
                           const ProgressFactory& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto& data = report.data;
  ReportFigures figures;
  figures.experiments = data.experiments.size();
  run_experiments(data.experiments, data.jobs, progress ? progress("experiments") : Progress{});
  figures.experiments_s = seconds_since(start);
  data.experiments_wall_s = figures.experiments_s;

  ensure_output_dir(options.out_dir);
  write_experiment_outputs(options.out_dir, data.experiments);

  const auto sweeps_start = std::chrono::steady_clock::now();
  std::set<std::string> taken;
  for (auto& [grid, points] : report.grids) {
    const std::string name = sweep_folder_name(grid.file, taken);
    SweepSection section;
    section.name = name;
    section.result = run_sweep(grid, std::move(points), data.jobs,
                               progress ? progress("sweep " + name) : Progress{});
    section.summary = sweep_summary(section.result);
    write_sweep(options.out_dir + "/sweeps/" + name, section.result);
    figures.sweep_runs += section.result.runs.size();
    data.sweeps.push_back(std::move(section));
  }
  figures.sweeps_s = seconds_since(sweeps_start);
  data.sweeps_wall_s = figures.sweeps_s;

  if (report.compare) {
    const auto compare_start = std::chrono::steady_clock::now();
    data.law_comparison = run_law_comparison(std::move(*report.compare), data.jobs,
                                             progress ? progress("every law") : Progress{});
    for (const auto& row : data.law_comparison->rows) {
      write_sweep(options.out_dir + "/law_comparison/" + row_folder_name(row.variant.label),
                  row.result);
      figures.compare_runs += row.result.runs.size();
    }
    write_file_atomically(options.out_dir + "/law_comparison.csv",
                          law_comparison_csv(*data.law_comparison));
    figures.compare_s = seconds_since(compare_start);
  }

  write_file_atomically(options.out_dir + "/comparison.csv", comparison_csv(data));
  write_file_atomically(options.out_dir + "/claims.json", claims_json(data).dump(2) + "\n");
  write_file_atomically(options.out_dir + "/index.html", render_report_page(data));
  figures.total_s = seconds_since(start);
  return figures;
}

nlohmann::json claims_json(const ReportData& data) {
  nlohmann::json out = nlohmann::json::array();
  const auto outcomes = judge_claims(data);
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& claim = data.claims->claims[i];
    nlohmann::json subjects = nlohmann::json::array();
    for (const auto& subject : outcomes[i].subjects)
      subjects.push_back(
          {{"subject", subject.subject},
           {"check", subject.check},
           {"holds", subject.holds ? nlohmann::json(*subject.holds) : nlohmann::json()},
           {"exercised", subject.exercised},
           {"evidence", subject.evidence}});
    out.push_back({{"id", claim.id},
                   {"text", claim.text},
                   {"verdict", verdict_text(outcomes[i].verdict)},
                   {"configurations", outcomes[i].configurations},
                   {"configurations_holding", outcomes[i].configurations_holding},
                   {"subjects", std::move(subjects)},
                   {"evidence", outcomes[i].evidence}});
  }
  return out;
}

std::string comparison_csv(const ReportData& data) {
  std::string out = "experiment,law,move,sensor";
  for (const auto& key : metric_keys()) out += "," + key;
  out += ",pass,failure\n";
  for (const auto& e : data.experiments) {
    if (!e.scenario.closed_loop) continue;
    out += csv_field(e.name) + "," + csv_field(law_of(e)) + "," + csv_field(move_of(e.scenario)) +
           "," + csv_field(sensor_of(e.scenario));
    const nlohmann::json* metrics = metrics_of(e);
    for (const auto& key : metric_keys())
      out += "," + (metrics ? csv_value(metrics->value(key, nlohmann::json())) : std::string());
    const std::string failure = metrics ? failure_reason(*metrics) : "run failed: " + e.error;
    out +=
        std::string(",") + (failure.empty() ? "true" : "false") + "," + csv_field(failure) + "\n";
  }
  return out;
}

}  // namespace servopneu::sim::report
