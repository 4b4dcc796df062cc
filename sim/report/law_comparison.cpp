#include "sim/report/law_comparison.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "firmware/control/law_bank.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "sim/report/svg_plot.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::sim::report {

namespace {

std::string number(double x, const char* format) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

std::string percent(std::size_t part, std::size_t whole) {
  return whole ? number(100.0 * static_cast<double>(part) / static_cast<double>(whole), "%.1f %%")
               : std::string("n/a");
}

double metric(const nlohmann::json& metrics, const char* key) {
  if (!metrics.is_object() || !metrics.contains(key) || !metrics[key].is_number())
    return std::nan("");
  return metrics[key].get<double>();
}

nlohmann::json p95(const std::vector<double>& samples) {
  const auto p = percentile(samples, 95.0);
  return p ? nlohmann::json(*p) : nlohmann::json();
}

const auto& parameter_object(const char* object) {
  const auto* d = fw::unit::parameter_named<float>(object);
  if (!d) throw ScenarioError(std::string("law comparison: no parameter object '") + object + "'");
  return *d;
}

// The effective value of a parameter object on a scenario (its unit's parameters).
double parameter_value(const Scenario& scenario, const char* object) {
  return parameter_object(object).get(scenario.controller.unit);
}

// The unit's default of a parameter object (a threshold's off value is another's default).
float default_value(const char* object) {
  return static_cast<float>(parameter_object(object).get(fw::unit::UnitParameters<float>{}));
}

// The shortest text that reads back as the same f32 ("0.002", not "0.00200000009").
std::string number_text(float x) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
  return std::string(buffer, end);
}

}  // namespace

const std::vector<AblationPart>& product_ablation_parts() {
  static const std::vector<AblationPart> parts = {
      {"product_smc.schedule.enabled", "gain schedule"},
      {"product_smc.feedforward", "feed-forward"},
      {"product_smc.endgame.enabled", "end-game"},
      // The parts added since, in the order of docs/control.md's parts table.
      {"product_smc.braking.enabled", "braking from the stopping distance"},
      {"product_smc.flow_gain.enabled", "flow gain per direction"},
      {"product_smc.learned_gain.enabled", "learned speed gain"},
      {"product_smc.breakaway_pulse.enabled", "breakaway pulse"},
      {"product_smc.creep_schedule.enabled", "creep schedule"},
      {"product_smc.load_flow_gain.enabled", "load-predicted flow gain"},
      {"product_smc.ring_guard.enabled", "ring guard"},
      {"product_smc.demand_warp.enabled", "held demand clock"},
      {"product_smc.endgame.edge_cross", "count edge crossing"},
      {"product_smc.observed_valve.enabled", "observed valve"},
      {"product_smc.lurch.first_counts", "first counts"},
      {"product_smc.lurch.count_creep", "count-sized creep"},
      {"product_smc.stuck_build.enabled", "stuck build"},
      // A gain, not a switch: its row sets it to 0 (off) from the default gain.
      {"product_smc.hold_brake", "hold brake"},
      // A frequency, not a switch: its row sets it to 0 (off).
      {"product_smc.schedule.rolloff", "speed loop roll-off"},
      // A speed, not a switch: off, the brakes let go at the end-game's rest speed, as they
      // did before they had their own.
      {"product_smc.endgame.brake_speed", "own brake speed", "product_smc.endgame.rest_speed"},
      // A time, not a switch: its row sets it to 0 (off).
      {"product_smc.endgame.toggle_time", "count toggle"},
  };
  return parts;
}

std::string ablation_off_value(const AblationPart& part) {
  return part.off_at_default_of ? number_text(default_value(part.off_at_default_of)) : "0";
}

std::string ablation_on_value(const AblationPart& part) {
  // A part on by default is on at its default (a gain, a time); one off by default at 1.
  const float own = default_value(part.object);
  return ablation_part_off(part, own) ? std::string("1") : number_text(own);
}

bool ablation_part_off(const AblationPart& part, double value) {
  const float off = part.off_at_default_of ? default_value(part.off_at_default_of) : 0.0f;
  return static_cast<float>(value) == off;
}

std::vector<LawVariant> law_comparison_variants(const Grid& grid) {
  std::vector<LawVariant> out;
  for (std::size_t i = 0; i < fw::control::kLawChoiceCount; ++i) {
    const std::string name = fw::control::choice_name(fw::control::law_choice(i));
    out.push_back({name, name, {}});
  }
  // Which way to switch each part: from what the product law runs on this grid's base.
  const std::string product = fw::control::law_name(fw::control::LawKind::product_smc);
  const Scenario base = load_scenario(grid.base_path, {"controller.law=\"" + product + "\""});
  for (const auto& part : product_ablation_parts()) {
    const bool on = !ablation_part_off(part, parameter_value(base, part.object));
    out.push_back({product + ", " + part.what + (on ? " off" : " on"),
                   product,
                   {std::string("controller.") + part.object + "=" +
                    (on ? ablation_off_value(part) : ablation_on_value(part))}});
  }
  return out;
}

LawFigures law_figures(const SweepResult& result) {
  LawFigures f;
  f.runs = result.runs.size();
  std::vector<double> overshoot_mm, abs_error_mm;
  for (const auto& run : result.runs) {
    if (run.failure.empty()) ++f.passed;
    if (run.run_error) {
      ++f.run_errors;
      continue;
    }
    const double counts = metric(run.metrics, "final_error_counts");
    if (std::isfinite(counts) && std::abs(counts) <= 1.0) ++f.within_one_count;
    overshoot_mm.push_back(metric(run.metrics, "overshoot_mm"));
    abs_error_mm.push_back(std::abs(metric(run.metrics, "final_error_mm")));
  }
  f.overshoot_p95_mm = p95(overshoot_mm);
  f.abs_final_error_p95_mm = p95(abs_error_mm);
  return f;
}

PreparedLawComparison prepare_law_comparison(const std::string& grid_path) {
  PreparedLawComparison prepared;
  prepared.grid = load_grid(grid_path);
  prepared.variants = law_comparison_variants(prepared.grid);
  for (const auto& variant : prepared.variants) {
    Grid grid = prepared.grid;
    grid.law = variant.law;
    for (const auto& assignment : variant.overrides) {
      const auto eq = assignment.find('=');
      grid.axes.push_back({assignment.substr(0, eq),
                           "law comparison row '" + variant.label + "'",
                           {assignment.substr(eq + 1)}});
    }
    try {
      prepared.points.push_back(expand_grid(grid));
    } catch (const ScenarioError& e) {
      throw ScenarioError("law comparison row '" + variant.label + "': " + e.what());
    }
  }
  return prepared;
}

LawComparison run_law_comparison(PreparedLawComparison prepared, unsigned jobs,
                                 const Progress& progress) {
  const auto start = std::chrono::steady_clock::now();
  LawComparison out;
  out.grid_file = prepared.grid.file;
  out.points = prepared.points.empty() ? 0 : prepared.points.front().size();
  std::size_t total = 0, done_before = 0;
  for (const auto& points : prepared.points) total += points.size();
  for (std::size_t v = 0; v < prepared.variants.size(); ++v) {
    Grid grid = prepared.grid;
    grid.law = prepared.variants[v].law;
    const std::size_t offset = done_before;
    const Progress row_progress =
        progress ? Progress([&progress, offset, total](std::size_t done, std::size_t) {
          progress(offset + done, total);
        })
                 : Progress{};
    done_before += prepared.points[v].size();
    LawComparisonRow row;
    row.variant = prepared.variants[v];
    row.result = run_sweep(grid, std::move(prepared.points[v]), jobs, row_progress);
    row.figures = law_figures(row.result);
    out.rows.push_back(std::move(row));
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::string law_comparison_csv(const LawComparison& comparison) {
  std::string out =
      "law,controller_law,overrides,runs,passed,pass_rate,within_one_count,"
      "within_one_count_rate,run_errors,overshoot_p95_mm,abs_final_error_p95_mm\n";
  for (const auto& row : comparison.rows) {
    const auto& f = row.figures;
    std::string overrides;
    for (const auto& o : row.variant.overrides) overrides += (overrides.empty() ? "" : " ") + o;
    const double n = static_cast<double>(f.runs);
    out += csv_field(row.variant.label) + "," + csv_field(row.variant.law) + "," +
           csv_field(overrides) + "," + std::to_string(f.runs) + "," + std::to_string(f.passed) +
           "," + csv_value(f.runs ? static_cast<double>(f.passed) / n : 0.0) + "," +
           std::to_string(f.within_one_count) + "," +
           csv_value(f.runs ? static_cast<double>(f.within_one_count) / n : 0.0) + "," +
           std::to_string(f.run_errors) + "," + csv_value(f.overshoot_p95_mm) + "," +
           csv_value(f.abs_final_error_p95_mm) + "\n";
  }
  return out;
}

std::string law_comparison_section(const LawComparison& comparison) {
  std::string out = "<section id=\"law-comparison\">\n<h2>Every law on one grid</h2>\n";
  out += "<p>Grid <code>" + xml_escape(comparison.grid_file) + "</code>";
  out += ": " + std::to_string(comparison.points) + " points per law, " +
         std::to_string(comparison.rows.size()) + " rows, " + number(comparison.wall_s, "%.1f") +
         " s. Every law runs with its own defaults on the same points (the grid's own law is "
         "replaced by each row's); the product law's ablation rows switch one part from the "
         "value the product law runs with (smc_fig14_15 and smc_fig17_18 are one preset: the "
         "thesis's two figures differ in the mounting, not in the law). Pass: <code>" +
         xml_escape(kPassCriterion) +
         "</code>. This is a representative grid that keeps the report short; "
         "docs/control.md has the figures on the full product grids "
         "(<code>scenarios/robustness/product.toml</code>, <code>product_long.toml</code>). "
         "The rows are also in <a href=\"law_comparison.csv\">law_comparison.csv</a>.</p>\n";
  out +=
      "<table class=\"law-comparison\">\n<tr><th>law</th><th>pass</th><th>within one "
      "count</th><th>overshoot p95 (mm)</th><th>|final error| p95 (um)</th><th>run "
      "errors</th></tr>\n";
  for (const auto& row : comparison.rows) {
    const auto& f = row.figures;
    const auto mm = [](const nlohmann::json& v) {
      return v.is_number() ? number(v.get<double>(), "%.3f") : std::string("n/a");
    };
    const auto um = [](const nlohmann::json& v) {
      return v.is_number() ? number(v.get<double>() * 1e3, "%.1f") : std::string("n/a");
    };
    out += "<tr><td>" + xml_escape(row.variant.label) + "</td><td>" + percent(f.passed, f.runs) +
           "</td><td>" + percent(f.within_one_count, f.runs) + "</td><td>" +
           mm(f.overshoot_p95_mm) + "</td><td>" + um(f.abs_final_error_p95_mm) + "</td><td>" +
           std::to_string(f.run_errors) + "</td></tr>\n";
  }
  return out + "</table>\n</section>\n";
}

}  // namespace servopneu::sim::report
