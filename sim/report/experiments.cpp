#include "sim/report/experiments.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "sim/closed_loop.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::sim::report {

namespace fs = std::filesystem;

namespace {

std::string mm(double m) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", m * 1e3);
  return buffer;
}

}  // namespace

std::vector<std::string> find_scenario_files(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ScenarioError(dir + ": not a folder of scenario files");
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".toml") continue;
    if (entry.path().filename() == kClaimsFile) continue;
    files.push_back(entry.path().string());
  }
  if (ec) throw ScenarioError(dir + ": cannot list the folder: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<Experiment> load_experiments(const std::string& dir) {
  std::vector<Experiment> experiments;
  for (const auto& file : find_scenario_files(dir)) {
    Experiment e;
    e.path = file;
    e.name = fs::path(file).lexically_relative(dir).replace_extension().generic_string();
    e.scenario = load_scenario(file);
    experiments.push_back(std::move(e));
  }
  return experiments;
}

void run_experiments(std::vector<Experiment>& experiments, unsigned jobs,
                     const Progress& progress) {
  run_in_parallel(
      experiments.size(), jobs,
      [&experiments](std::size_t i) {
        auto& e = experiments[i];
        try {
          e.result = run_scenario(e.scenario);
        } catch (const std::exception& error) {
          e.error = error.what();
        }
      },
      progress);
}

void write_experiment_outputs(const std::string& dir, const std::vector<Experiment>& experiments) {
  for (const auto& e : experiments) {
    const std::string run_dir = dir + "/runs/" + e.name;
    ensure_output_dir(run_dir);
    if (e.result) {
      write_file_atomically(run_dir + "/trace.csv", e.result->trace.to_csv());
      write_file_atomically(run_dir + "/summary.json", e.result->summary.dump(2) + "\n");
    } else {
      write_file_atomically(run_dir + "/error.txt", e.error + "\n");
    }
  }
}

std::string law_of(const Experiment& experiment) {
  if (!experiment.scenario.closed_loop) return "open loop";
  const auto parameters = scenario_to_json(experiment.scenario);
  if (parameters.contains("controller") && parameters["controller"].contains("law") &&
      parameters["controller"]["law"].is_string())
    return parameters["controller"]["law"].get<std::string>();
  return "?";
}

std::string move_of(const Scenario& s) {
  // Read through the key table, so the report names what the scenario keys name.
  const auto p = scenario_to_json(s);
  auto value = [&p](const char* section, const char* key) {
    return p.contains(section) && p[section].contains(key) && p[section][key].is_number()
               ? p[section][key].get<double>()
               : 0.0;
  };
  std::string text = s.axis.preset + ", ";
  if (!s.closed_loop) {
    text += "open loop from " + mm(s.input.start_position_m) + " mm";
  } else if (s.demand.kind == DemandKind::sequence && !s.demand.sequence_m.empty()) {
    text += "sequence from " + mm(s.demand.from_m) + " mm to " +
            mm(s.demand.sequence_m.back().second) + " mm";
  } else {
    text += mm(s.demand.from_m) + " -> " + mm(s.demand.to_m) + " mm";
  }
  char load[128];
  std::snprintf(load, sizeof load, ", %g kg, %g deg, %g bar", value("axis", "payload_kg"),
                value("axis", "inclination_deg"), value("supply", "pressure_bar_gauge"));
  text += load;
  if (const double spring = value("axis", "spring_n_per_m"); spring > 0) {
    std::snprintf(load, sizeof load, ", spring %g N/m", spring);
    text += load;
  }
  return text;
}

std::string sensor_of(const Scenario& s) {
  const auto parameters = scenario_to_json(s);
  if (parameters.contains("sensor") && parameters["sensor"].contains("kind"))
    return parameters["sensor"]["kind"].get<std::string>();
  return "?";
}

const nlohmann::json* metrics_of(const Experiment& experiment) {
  if (!experiment.result) return nullptr;
  const auto& summary = experiment.result->summary;
  const auto it = summary.find("metrics");
  return it != summary.end() && it->is_object() ? &*it : nullptr;
}

std::optional<fw::control::SlidingModeParams<float>> smc_of(const Experiment& experiment) {
  if (!experiment.scenario.closed_loop) return std::nullopt;
  const auto& unit = experiment.scenario.controller.unit;
  if (unit.law_kind != fw::control::LawKind::smc) return std::nullopt;
  return unit.law.smc;
}

std::vector<std::pair<std::string, nlohmann::json>> law_parameters(const Experiment& experiment) {
  std::vector<std::pair<std::string, nlohmann::json>> out;
  if (!experiment.scenario.closed_loop) return out;
  // The law's parameter block: smc.* for every sliding mode configuration.
  const std::string prefix =
      std::string(fw::control::law_name(experiment.scenario.controller.unit.law_kind)) + ".";
  const auto parameters = scenario_to_json(experiment.scenario);
  if (!parameters.contains("controller")) return out;
  for (const auto& [key, value] : parameters["controller"].items())
    if (key.starts_with(prefix)) out.emplace_back(key.substr(prefix.size()), value);
  return out;
}

}  // namespace servopneu::sim::report
