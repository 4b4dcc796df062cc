#include "sim/report/report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sim/report/experiment_plots.hpp"
#include "sim/report/svg_plot.hpp"
#include "sim/sensor_readout.hpp"

namespace servopneu::sim::report {

namespace {

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1500px; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #bbb; margin-top: 2em; }
h3 { margin-top: 1.6em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.6em 0; }
th, td { border: 1px solid #ccc; padding: 3px 6px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.reproduces, .pass { background: #dff3df; } .does-not-reproduce, .fail { background: #f8dcdc; }
.not-judged { background: #f4efd8; }
.plots { display: flex; flex-wrap: wrap; gap: 8px; } svg.plot { border: 1px solid #ddd; }
.meta, .note { color: #555; font-size: 0.9em; } ul.evidence { margin: 0; padding-left: 1.2em; }
code { background: #f4f4f4; padding: 0 3px; }
tr.group td { background: #e8eef6; font-weight: bold; }
td.pass, td.fail { min-width: 9em; }
div.wide { overflow-x: auto; }
)";

std::string esc(const std::string& text) {
  return xml_escape(text);
}

std::string number(double x, const char* format = "%.4g") {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "<td class=\"num\">n/a</td>";
  if (v.is_boolean()) return std::string("<td>") + (v.get<bool>() ? "yes" : "no") + "</td>";
  if (v.is_number()) {
    // Counts and large figures in full (13824, not 1.382e+04); the rest to 4 digits.
    const double x = v.get<double>();
    const bool whole = std::abs(x) >= 1e4 || (x == std::round(x) && std::abs(x) < 1e12);
    return "<td class=\"num\">" + number(x, whole ? "%.0f" : "%.4g") + "</td>";
  }
  return "<td>" + esc(v.dump()) + "</td>";
}

// A column heading that may break after its underscores (the metric names are long).
std::string heading(const std::string& key) {
  std::string out = "<th>";
  for (const char c : esc(key)) out += c == '_' ? std::string("_<wbr>") : std::string(1, c);
  return out + "</th>";
}

std::string anchor(const std::string& name) {
  std::string out = "exp-";
  for (const char c : name)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ? c : '.';
  return out;
}

std::string css_class(Verdict v) {
  switch (v) {
    case Verdict::reproduces:
      return "reproduces";
    case Verdict::does_not_reproduce:
      return "does-not-reproduce";
    case Verdict::not_judged:
      return "not-judged";
  }
  return "not-judged";
}

const Experiment* find(const ReportData& data, const std::string& name) {
  for (const auto& e : data.experiments)
    if (e.name == name) return &e;
  return nullptr;
}

std::string claims_section(const ReportData& data) {
  std::string out = "<section id=\"claims\">\n<h2>The thesis's claims on the twin</h2>\n";
  if (!data.claims) {
    return out + "<p class=\"note\">The folder has no " + std::string(kClaimsFile) +
           ": no claim is judged.</p>\n</section>\n";
  }
  std::vector<std::string> missing;
  for (const auto& name : data.claims->experiments)
    if (!find(data, name)) missing.push_back(name);
  if (!missing.empty()) {
    out += "<p class=\"fail\">Missing from " + esc(data.scenario_dir) + ": ";
    for (std::size_t i = 0; i < missing.size(); ++i)
      out += (i ? ", " : "") + std::string("<code>") + esc(missing[i]) + ".toml</code>";
    out += ". Claims that need them are not judged.</p>\n";
  }
  out +=
      "<p class=\"note\">Each claim is judged from the measured metrics of the scenarios "
      "named in " +
      esc(data.claims->path) +
      " (docs/metrics.md defines them). "
      "A claim that does not reproduce is a finding about the laws on this twin; the twin "
      "is not tuned to make it hold.</p>\n";
  out += "<table>\n<tr><th>claim</th><th>verdict</th><th>measured</th></tr>\n";
  const auto outcomes = judge_claims(data);
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& claim = data.claims->claims[i];
    const auto& outcome = outcomes[i];
    out += "<tr><td><b>" + esc(claim.id) + "</b>: " + esc(claim.text) + "</td><td class=\"" +
           css_class(outcome.verdict) + "\">" + verdict_text(outcome.verdict) +
           "</td><td><ul class=\"evidence\">";
    for (const auto& line : outcome.evidence) out += "<li>" + esc(line) + "</li>";
    out += "</ul></td></tr>\n";
  }
  return out + "</table>\n</section>\n";
}

std::string comparison_section(const ReportData& data) {
  std::string out =
      "<section id=\"comparison\">\n<h2>All laws on the same moves</h2>\n"
      "<p class=\"note\">Grouped by move. Pass: " +
      std::string(kPassCriterion) + ".</p>\n";
  // Experiments with the same move side by side, in name order within a move.
  std::map<std::string, std::vector<const Experiment*>> by_move;
  for (const auto& e : data.experiments)
    if (e.scenario.closed_loop) by_move[move_of(e.scenario)].push_back(&e);
  out += "<div class=\"wide\"><table>\n<tr><th>experiment</th><th>law</th><th>sensor</th>";
  for (const auto& key : metric_keys()) out += heading(key);
  out += "<th>pass</th></tr>\n";
  const std::string columns = std::to_string(metric_keys().size() + 4);
  for (const auto& [move, experiments] : by_move) {
    out += "<tr class=\"group\"><td colspan=\"" + columns + "\">" + esc(move) + "</td></tr>\n";
    for (const Experiment* e : experiments) {
      out += "<tr><td><a href=\"#" + anchor(e->name) + "\">" + esc(e->name) + "</a></td><td>" +
             esc(law_of(*e)) + "</td><td>" + esc(sensor_of(e->scenario)) + "</td>";
      const nlohmann::json* metrics = metrics_of(*e);
      if (!metrics) {
        out += "<td class=\"fail\" colspan=\"" + std::to_string(metric_keys().size() + 1) +
               "\">run failed: " + esc(e->error) + "</td></tr>\n";
        continue;
      }
      for (const auto& key : metric_keys()) out += cell(metrics->value(key, nlohmann::json()));
      const std::string failure = failure_reason(*metrics);
      out += failure.empty() ? "<td class=\"pass\">pass</td>"
                             : "<td class=\"fail\">" + esc(failure) + "</td>";
      out += "</tr>\n";
    }
  }
  return out + "</table></div>\n</section>\n";
}

std::string percentile_cell(const nlohmann::json& p, const char* key) {
  return cell(p.contains(key) ? p[key] : nlohmann::json());
}

std::string sweep_block(const SweepSection& sweep) {
  const auto& s = sweep.summary;
  const std::string href = "sweeps/" + sweep.name + "/";
  std::string out =
      "<h3>" + esc(sweep.name) + "</h3>\n<p>Grid <code>" + esc(s.value("grid", "")) +
      "</code>, law <b>" + esc(s["law"].is_string() ? s["law"].get<std::string>() : "of the base") +
      "</b>: " + std::to_string(s.value("runs", 0)) + " runs, " +
      std::to_string(s.value("passed", 0)) + " pass (" +
      number(100.0 * s.value("pass_rate", 0.0), "%.1f") + " %), " +
      std::to_string(s.value("run_errors", 0)) + " run errors, " +
      std::to_string(s.value("settled_runs", 0)) +
      " settled. Pass: " + esc(s.value("pass_criterion", "")) + ". <a href=\"" + href +
      "runs.csv\">runs.csv</a>, <a href=\"" + href + "summary.json\">summary.json</a>.</p>\n";
  out += "<table>\n<tr><th>figure</th><th>p50</th><th>p90</th><th>p95</th><th>max</th></tr>\n";
  for (const auto& [key, value] : s["percentiles"].items()) {
    out += "<tr><td>" + esc(key) + "</td>" + percentile_cell(value, "p50") +
           percentile_cell(value, "p90") + percentile_cell(value, "p95") +
           percentile_cell(value, "max") + "</tr>\n";
  }
  out += "</table>\n<p class=\"note\">" + esc(s.value("percentile_note", "")) + "</p>\n";
  out += "<table>\n<tr><th>key</th><th>value: pass rate (runs)</th></tr>\n";
  for (const auto& row : s["by_key"]) {
    out += "<tr><td>" + esc(row["key"].get<std::string>()) + "</td><td>";
    for (const auto& v : row["values"])
      out += esc(v["value"].get<std::string>()) + ": " +
             number(100.0 * v["pass_rate"].get<double>(), "%.0f") + " % (" +
             std::to_string(v["runs"].get<std::size_t>()) + ") &nbsp; ";
    out += "</td></tr>\n";
  }
  out += "</table>\n";
  const auto& failing = s["failing"];
  if (!failing.empty()) {
    constexpr std::size_t kShown = 15;
    out += "<p>Failing points" +
           (failing.size() > kShown ? " (the first " + std::to_string(kShown) + " of " +
                                          std::to_string(failing.size()) + "; all in runs.csv)"
                                    : std::string()) +
           ":</p>\n<ul>";
    for (std::size_t i = 0; i < std::min(kShown, failing.size()); ++i) {
      // In the grid's key order (by_key keeps it; a JSON object does not).
      std::string values;
      for (const auto& row : s["by_key"]) {
        const std::string key = row["key"].get<std::string>();
        values += (values.empty() ? "" : ", ") + key + " = " +
                  failing[i]["values"][key].get<std::string>();
      }
      out += "<li>#" + std::to_string(failing[i]["index"].get<std::size_t>()) + " " + esc(values) +
             ": " + esc(failing[i]["failure"].get<std::string>()) + "</li>";
    }
    out += "</ul>\n";
  }
  return out;
}

std::string robustness_section(const ReportData& data) {
  std::string out = "<section id=\"robustness\">\n<h2>Robustness</h2>\n";
  if (data.sweeps.empty())
    return out +
           "<p class=\"note\">No sweep was run (servopneu report ... --sweep GRID.toml "
           "adds one).</p>\n</section>\n";
  out += "<p class=\"note\">" + std::to_string(data.sweeps.size()) + " sweeps in " +
         number(data.sweeps_wall_s, "%.1f") + " s.</p>\n";
  // The sweeps side by side (the baseline's figures beside the best law's), then each.
  out +=
      "<table>\n<tr><th>sweep</th><th>law</th><th>runs</th><th>pass rate</th>"
      "<th>settled</th><th>p95 |final_error_counts|</th><th>p95 overshoot_mm</th>"
      "<th>max overshoot_mm</th><th>p95 settling_time_s</th></tr>\n";
  for (const auto& sweep : data.sweeps) {
    const auto& s = sweep.summary;
    const auto& p = s["percentiles"];
    out += "<tr><td>" + esc(sweep.name) + "</td><td>" +
           esc(s["law"].is_string() ? s["law"].get<std::string>() : "of the base") + "</td>" +
           cell(s["runs"]) + "<td class=\"num\">" +
           number(100.0 * s.value("pass_rate", 0.0), "%.1f") + " %</td>" + cell(s["settled_runs"]) +
           percentile_cell(p["abs_final_error_counts"], "p95") +
           percentile_cell(p["overshoot_mm"], "p95") + percentile_cell(p["overshoot_mm"], "max") +
           percentile_cell(p["settling_time_s"], "p95") + "</tr>\n";
  }
  out += "</table>\n";
  for (const auto& sweep : data.sweeps) out += sweep_block(sweep);
  return out + "</section>\n";
}

std::string experiment_block(const Experiment& e) {
  const std::string href = "runs/" + e.name + "/";
  std::string out = "<h3 id=\"" + anchor(e.name) + "\">" + esc(e.name) + "</h3>\n<p>" +
                    esc(law_of(e)) + "; " + esc(move_of(e.scenario)) + "; sensor " +
                    esc(sensor_of(e.scenario)) + ". <a href=\"" + href +
                    "trace.csv\">trace.csv</a>, " + "<a href=\"" + href +
                    "summary.json\">summary.json</a>.</p>\n";
  if (!e.result) return out + "<p class=\"fail\">The run failed: " + esc(e.error) + "</p>\n";
  if (const nlohmann::json* metrics = metrics_of(e)) {
    out += "<table><tr>";
    for (const auto& key : metric_keys()) out += heading(key);
    out += "</tr><tr>";
    for (const auto& key : metric_keys()) out += cell(metrics->value(key, nlohmann::json()));
    out += "</tr></table>\n";
  }
  out += "<div class=\"plots\">\n";
  const double resolution_m = SensorReadout::resolution_of(e.scenario.axis.sensor);
  for (const auto& plot : experiment_plots(e.result->trace, resolution_m)) out += render_svg(plot);
  return out + "</div>\n";
}

}  // namespace

std::vector<ClaimOutcome> judge_claims(const ReportData& data) {
  std::vector<ClaimOutcome> outcomes;
  if (!data.claims) return outcomes;
  const MetricsLookup lookup = [&data](const std::string& name,
                                       std::string* why) -> const nlohmann::json* {
    const Experiment* e = find(data, name);
    if (!e) {
      *why = "missing (no " + name + ".toml in the folder)";
      return nullptr;
    }
    if (!e->result) {
      *why = "run failed: " + e->error;
      return nullptr;
    }
    const nlohmann::json* metrics = metrics_of(*e);
    if (!metrics) *why = "open loop, no positioning metrics";
    return metrics;
  };
  for (const auto& claim : data.claims->claims) outcomes.push_back(judge_claim(claim, lookup));
  return outcomes;
}

std::string render_report_page(const ReportData& data) {
  std::size_t failed = 0;
  for (const auto& e : data.experiments) failed += e.result ? 0 : 1;
  const double rate = data.experiments_wall_s > 0
                          ? static_cast<double>(data.experiments.size()) / data.experiments_wall_s
                          : 0.0;
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<title>servopneu report: " +
      esc(data.scenario_dir) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>servopneu: the thesis's experiments reproduced on the twin</h1>\n";
  out += "<p class=\"meta\">Scenario folder <code>" + esc(data.scenario_dir) +
         "</code>: " + std::to_string(data.experiments.size()) + " experiments (" +
         std::to_string(failed) + " failed to run) in " + number(data.experiments_wall_s, "%.2f") +
         " s on " + std::to_string(data.jobs) + " threads, " + number(rate, "%.1f") +
         " experiments/s. Every plot and table is computed from the runs beside this page "
         "(<code>runs/&lt;name&gt;/trace.csv</code>).</p>\n";
  out +=
      "<p><a href=\"#claims\">Claims</a> | <a href=\"#comparison\">Comparison</a> | "
      "<a href=\"#robustness\">Robustness</a> | <a href=\"#experiments\">Experiments</a></p>\n";
  out += claims_section(data);
  out += comparison_section(data);
  out += robustness_section(data);
  out += "<section id=\"experiments\">\n<h2>Experiments</h2>\n<p>";
  for (std::size_t i = 0; i < data.experiments.size(); ++i)
    out += (i ? " | " : "") + std::string("<a href=\"#") + anchor(data.experiments[i].name) +
           "\">" + esc(data.experiments[i].name) + "</a>";
  out += "</p>\n";
  for (const auto& e : data.experiments) out += experiment_block(e);
  out += "</section>\n</body>\n</html>\n";
  return out;
}

}  // namespace servopneu::sim::report
