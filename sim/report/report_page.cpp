#include "sim/report/report_page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "sim/report/experiment_plots.hpp"
#include "sim/report/figure_html.hpp"
#include "sim/report/heat_map.hpp"
#include "sim/report/svg_plot.hpp"
#include "sim/sensor_readout.hpp"

namespace servopneu::sim::report {

namespace {

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1800px; padding: 0 1em; color: #222; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #bbb; margin-top: 2em; }
h3 { margin-top: 1.8em; margin-bottom: 0.3em; }
table { border-collapse: collapse; font-size: 0.85em; margin: 0.6em 0; }
th, td { border: 1px solid #ccc; padding: 3px 6px; text-align: left; vertical-align: top; }
th { background: #f0f0f0; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
.reproduces, .pass, .holds { background: #dff3df; }
.does-not-reproduce, .fail, .fails { background: #f8dcdc; }
.not-judged { background: #f4efd8; } .partly-reproduces { background: #fbe9c6; }
.not-exercised { background: #e4e8f4; }
.plots { display: grid; grid-template-columns: repeat(auto-fill, minmax(520px, 1fr)); gap: 12px; }
figure.fig { margin: 0; } figure.fig svg { display: block; width: 100%; max-width: 760px; height: auto; border: 1px solid #ddd; }
figure.wide { grid-column: 1 / -1; } figure.wide svg { max-width: 1150px; }
figure.heat svg { width: auto; max-width: 100%; }
.heats { display: flex; flex-wrap: wrap; gap: 12px; align-items: flex-start; }
figcaption { font-size: 0.8em; color: #555; margin-top: 2px; }
.downloads a { margin-right: 0.5em; }
.meta, .note { color: #555; font-size: 0.9em; } ul.evidence { margin: 0; padding-left: 1.2em; }
p.caption { max-width: 75em; margin: 0.2em 0 0.5em; } p.design { font-size: 0.9em; max-width: 75em; }
code { background: #f4f4f4; padding: 0 3px; }
tr.group td { background: #e8eef6; font-weight: bold; }
td.pass, td.fail { min-width: 14em; }
div.wide { overflow-x: auto; }
table.configurations td { border-color: #ddd; }
details { font-size: 0.85em; margin: 0.3em 0; }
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
    case Verdict::partly_reproduces:
      return "partly-reproduces";
    case Verdict::does_not_reproduce:
      return "does-not-reproduce";
    case Verdict::not_judged:
      return "not-judged";
    case Verdict::not_exercised:
      return "not-exercised";
  }
  return "not-judged";
}

const Experiment* find(const ReportData& data, const std::string& name) {
  for (const auto& e : data.experiments)
    if (e.name == name) return &e;
  return nullptr;
}

double resolution_um(const Experiment& e) {
  return SensorReadout::resolution_of(e.scenario.axis.sensor) * 1e6;
}

// The final error as a length beside the count: a count is 10 um on the incremental
// encoder and 1 um on the absolute transducer.
std::string final_error_um_cell(const nlohmann::json& metrics) {
  const auto v = metrics.value("final_error_mm", nlohmann::json());
  if (!v.is_number()) return "<td class=\"num\">n/a</td>";
  return "<td class=\"num\">" + number(v.get<double>() * 1e3, "%.1f") + "</td>";
}

// The metric columns, with the final error in um and the count's size next to the counts.
std::string metric_headings() {
  std::string out;
  for (const auto& key : metric_keys()) {
    out += heading(key);
    if (key == "final_error_counts") out += "<th>final error [um]</th><th>1 count [um]</th>";
  }
  return out;
}

std::string metric_cells(const Experiment& e, const nlohmann::json& metrics) {
  std::string out;
  for (const auto& key : metric_keys()) {
    out += cell(metrics.value(key, nlohmann::json()));
    if (key == "final_error_counts")
      out += final_error_um_cell(metrics) + "<td class=\"num\">" + number(resolution_um(e), "%g") +
             "</td>";
  }
  return out;
}
constexpr std::size_t kExtraMetricColumns = 2;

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
      " (docs/metrics.md defines them). A claim made for several configurations is judged "
      "per configuration: <i>partly reproduces</i> says how many hold, and the table beside "
      "it which. A claim that does not reproduce is a finding about the laws on this twin; "
      "the twin is not tuned to make it hold.</p>\n";
  out += "<table>\n<tr><th>claim</th><th>verdict</th><th>measured, per configuration</th></tr>\n";
  const auto outcomes = judge_claims(data);
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    const auto& claim = data.claims->claims[i];
    const auto& outcome = outcomes[i];
    std::string verdict = verdict_text(outcome.verdict);
    if (outcome.configurations > 0)
      verdict += "<br><span class=\"note\">" + std::to_string(outcome.configurations_holding) +
                 " of " + std::to_string(outcome.configurations) + " configurations hold</span>";
    out += "<tr><td><b>" + esc(claim.id) + "</b>: " + esc(claim.text) + "</td><td class=\"" +
           css_class(outcome.verdict) + "\">" + verdict +
           "</td><td><table class=\"configurations\">";
    for (const auto& subject : outcome.subjects) {
      const char* state = !subject.exercised ? "not-exercised"
                          : !subject.holds   ? "not-judged"
                                             : (*subject.holds ? "holds" : "fails");
      const char* word = !subject.exercised ? "not exercised"
                         : !subject.holds   ? "not judged"
                                            : (*subject.holds ? "holds" : "fails");
      out += "<tr><td><a href=\"#" + anchor(subject.subject) + "\">" + esc(subject.subject) +
             "</a></td><td class=\"" + state + "\">" + word + "</td><td>" + esc(subject.evidence) +
             "</td></tr>";
    }
    out += "</table></td></tr>\n";
  }
  return out + "</table>\n</section>\n";
}

// A qualitative palette for many lines on one plot (one colour per experiment).
const char* palette(std::size_t i) {
  static constexpr const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                            "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf",
                                            "#393b79", "#ad494a", "#637939", "#843c39", "#7b4173",
                                            "#3182bd", "#e6550d", "#31a354", "#756bb1", "#636363"};
  return kColors[i % (sizeof kColors / sizeof kColors[0])];
}

std::string file_stem(const std::string& prefix, const std::string& id) {
  std::string out;
  for (const char c : prefix + "-" + id)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out;
}

// Every law that ran this move, on one time response and one error plot near the target.
std::string overlay_figures(const std::string& move, const std::vector<const Experiment*>& runs,
                            std::size_t group) {
  std::vector<const Experiment*> ran;
  for (const Experiment* e : runs)
    if (e->result) ran.push_back(e);
  if (ran.size() < 2) return "";
  Plot response;
  response.id = "all_laws_time_response";
  response.title = "All laws on " + move + ": time response";
  response.x_label = "t [s]";
  response.y_label = "x [mm]";
  Plot near;
  near.id = "all_laws_error_near_target";
  near.title = "All laws: true error y_d - x near the target";
  near.x_label = "t [s]";
  near.y_label = "y_d - x [mm]";
  // The window: 25 counts of the coarsest sensor around the target, widened to hold every
  // final error up to ten times that; a law that ends further away is named, not drawn.
  double coarsest_mm = 0;
  for (const Experiment* e : ran) coarsest_mm = std::max(coarsest_mm, resolution_um(*e) * 1e-3);
  const double pad_mm = 25 * coarsest_mm;
  double lo = -pad_mm, hi = pad_mm;
  std::vector<std::string> off_scale;
  for (std::size_t k = 0; k < ran.size(); ++k) {
    const Experiment& e = *ran[k];
    const auto& trace = e.result->trace;
    const auto t = trace.column("t_s");
    auto x = trace.column("x_m");
    auto error = trace.column("y_d_m");
    for (std::size_t i = 0; i < x.size(); ++i) {
      error[i] = (error[i] - x[i]) * 1e3;
      x[i] *= 1e3;
    }
    response.series.push_back({e.name, t, x, palette(k), false});
    const double final_mm = error.empty() ? 0.0 : error.back();
    if (std::abs(final_mm) <= 10 * pad_mm) {
      lo = std::min(lo, final_mm - pad_mm);
      hi = std::max(hi, final_mm + pad_mm);
    } else {
      off_scale.push_back(e.name + " (" + number(final_mm, "%.3g") + " mm)");
    }
    near.series.push_back({e.name, t, std::move(error), palette(k), false});
  }
  {
    const auto t = ran.front()->result->trace.column("t_s");
    auto y_d = ran.front()->result->trace.column("y_d_m");
    for (double& v : y_d) v *= 1e3;
    response.series.push_back({"y_d", t, std::move(y_d), "#000000", true});
  }
  near.y_range = std::pair{lo, hi};
  for (Plot* p : {&response, &near}) {
    p->width_px = 1000;
    p->legend_column_px = 210;
    p->height_px = std::max(300, 60 + 14 * static_cast<int>(p->series.size()));
  }
  const std::string stem = "move" + std::to_string(group + 1);
  std::string out = "<div class=\"plots\">\n";
  out += figure_html(render_svg(response), file_stem(stem, response.id));
  std::string caption =
      "Window: 25 counts of the coarsest sensor around the target, widened to "
      "every final error.";
  if (!off_scale.empty()) {
    caption += " Ending off this scale:";
    for (const auto& name : off_scale) caption += " " + esc(name);
    caption += ".";
  }
  out += figure_html(render_svg(near), file_stem(stem, near.id), caption);
  // Both overlays span the page's width.
  std::size_t at = 0;
  while ((at = out.find("<figure class=\"fig\">", at)) != std::string::npos)
    out.replace(at, 20, "<figure class=\"fig wide\">");
  return out + "</div>\n";
}

std::string comparison_section(const std::vector<const Experiment*>& order) {
  std::string out =
      "<section id=\"comparison\">\n<h2>All laws on the same moves</h2>\n"
      "<p class=\"note\">Grouped by move, in the thesis's order within a move. Pass: " +
      std::string(kPassCriterion) +
      ". The final error is given in counts (what the unit sees) and in um (the true "
      "position): a count is 10 um on the incremental encoder and 1 um on the absolute "
      "transducer.</p>\n";
  // Experiments with the same move side by side.
  std::vector<std::pair<std::string, std::vector<const Experiment*>>> by_move;
  for (const Experiment* e : order) {
    if (!e->scenario.closed_loop) continue;
    const std::string move = move_of(e->scenario);
    auto it = std::find_if(by_move.begin(), by_move.end(),
                           [&move](const auto& group) { return group.first == move; });
    if (it == by_move.end()) {
      by_move.push_back({move, {}});
      it = by_move.end() - 1;
    }
    it->second.push_back(e);
  }
  // The verdict next to the name, where a narrow window still shows it.
  out +=
      "<div class=\"wide\"><table>\n<tr><th>experiment</th><th>law</th><th>sensor</th>"
      "<th>pass</th>";
  out += metric_headings();
  out += "</tr>\n";
  const std::size_t metric_columns = metric_keys().size() + kExtraMetricColumns;
  const std::string columns = std::to_string(metric_columns + 4);
  for (const auto& [move, experiments] : by_move) {
    out += "<tr class=\"group\"><td colspan=\"" + columns + "\">" + esc(move) + "</td></tr>\n";
    for (const Experiment* e : experiments) {
      out += "<tr><td><a href=\"#" + anchor(e->name) + "\">" + esc(e->name) + "</a></td><td>" +
             esc(law_of(*e)) + "</td><td>" + esc(sensor_of(e->scenario)) + "</td>";
      const nlohmann::json* metrics = metrics_of(*e);
      if (!metrics) {
        out += "<td class=\"fail\" colspan=\"" + std::to_string(metric_columns + 1) +
               "\">run failed: " + esc(e->error) + "</td></tr>\n";
        continue;
      }
      const std::string failure = failure_reason(*metrics);
      out += failure.empty() ? "<td class=\"pass\">pass</td>"
                             : "<td class=\"fail\">" + esc(failure) + "</td>";
      out += metric_cells(*e, *metrics) + "</tr>\n";
    }
  }
  out += "</table></div>\n";
  for (std::size_t g = 0; g < by_move.size(); ++g) {
    const std::string figures = overlay_figures(by_move[g].first, by_move[g].second, g);
    if (figures.empty()) continue;
    out += "<h3>" + esc(by_move[g].first) + ": every law</h3>\n" + figures;
  }
  return out + "</section>\n";
}

std::string percentile_cell(const nlohmann::json& p, const char* key) {
  return cell(p.contains(key) ? p[key] : nlohmann::json());
}

// Settling time over the runs that settled, and how many did not: the summary's percentile
// counts a run that never settled as infinitely slow, so it is null as soon as more runs
// than it leaves out never settled.
struct SettledFigures {
  std::size_t never_settled = 0;
  nlohmann::json p50, p90, p95, max;
};

SettledFigures settled_figures(const SweepResult& result) {
  std::vector<double> times;
  SettledFigures f;
  for (const auto& run : result.runs) {
    const auto t = run.metrics.is_object() ? run.metrics.value("settling_time_s", nlohmann::json())
                                           : nlohmann::json();
    if (t.is_number()) {
      times.push_back(t.get<double>());
    } else {
      ++f.never_settled;
    }
  }
  auto at = [&times](double p) {
    const auto v = percentile(times, p);
    return v ? nlohmann::json(*v) : nlohmann::json();
  };
  f.p50 = at(50);
  f.p90 = at(90);
  f.p95 = at(95);
  f.max = at(100);
  return f;
}

constexpr const char* kSettlingNote =
    "A run that never settles has no settling time; over all runs it counts as infinitely "
    "slow, so a percentile over all runs is n/a as soon as more runs never settle than it "
    "leaves out. Settling times here are over the runs that settled, with the count of "
    "those that did not (run errors included).";

std::string heat_maps(const SweepSection& sweep) {
  const auto pairs = heat_map_pairs(sweep.result.grid);
  if (pairs.empty()) return "";
  std::string out = "<div class=\"heats\">\n";
  for (const auto& [x_key, y_key] : pairs) {
    const auto map = pass_rate_map(sweep.result, x_key, y_key);
    if (!map) continue;
    std::string figure = figure_html(render_heat_map(*map), file_stem(sweep.name, map->id),
                                     "Every other grid key pooled.");
    figure.replace(0, 20, "<figure class=\"fig heat\">");
    out += figure;
  }
  return out + "</div>\n";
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
  out += heat_maps(sweep);
  out += "<table>\n<tr><th>figure</th><th>p50</th><th>p90</th><th>p95</th><th>max</th></tr>\n";
  for (const auto& [key, value] : s["percentiles"].items()) {
    out += "<tr><td>" + esc(key) + "</td>" + percentile_cell(value, "p50") +
           percentile_cell(value, "p90") + percentile_cell(value, "p95") +
           percentile_cell(value, "max") + "</tr>\n";
  }
  const SettledFigures settled = settled_figures(sweep.result);
  out += "<tr><td>settling_time_s over the settled runs (" + std::to_string(settled.never_settled) +
         " never settled)</td>" + cell(settled.p50) + cell(settled.p90) + cell(settled.p95) +
         cell(settled.max) + "</tr>\n";
  std::string note = s.value("percentile_note", "");
  if (!note.empty() && note.back() != '.') note += '.';
  out += "</table>\n<p class=\"note\">" + esc(note) + "</p>\n";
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
    out += "<details><summary>Failing points" +
           (failing.size() > kShown ? " (the first " + std::to_string(kShown) + " of " +
                                          std::to_string(failing.size()) + "; all in runs.csv)"
                                    : std::string()) +
           "</summary>\n<ul>";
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
    out += "</ul></details>\n";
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
         number(data.sweeps_wall_s, "%.1f") + " s. " + kSettlingNote + "</p>\n";
  // The sweeps side by side (the baseline's figures beside the best law's), then each.
  out +=
      "<table>\n<tr><th>sweep</th><th>law</th><th>runs</th><th>pass rate</th>"
      "<th>settled</th><th>p95 |final_error_counts|</th><th>p95 overshoot_mm</th>"
      "<th>max overshoot_mm</th><th>p95 settling_time_s of the settled runs</th>"
      "<th>never settled</th></tr>\n";
  for (const auto& sweep : data.sweeps) {
    const auto& s = sweep.summary;
    const auto& p = s["percentiles"];
    const SettledFigures settled = settled_figures(sweep.result);
    out +=
        "<tr><td><a href=\"#sweep-" + esc(sweep.name) + "\">" + esc(sweep.name) + "</a></td><td>" +
        esc(s["law"].is_string() ? s["law"].get<std::string>() : "of the base") + "</td>" +
        cell(s["runs"]) + "<td class=\"num\">" + number(100.0 * s.value("pass_rate", 0.0), "%.1f") +
        " %</td>" + cell(s["settled_runs"]) + percentile_cell(p["abs_final_error_counts"], "p95") +
        percentile_cell(p["overshoot_mm"], "p95") + percentile_cell(p["overshoot_mm"], "max") +
        cell(settled.p95) + cell(nlohmann::json(settled.never_settled)) + "</tr>\n";
  }
  out += "</table>\n";
  for (const auto& sweep : data.sweeps)
    out += "<div id=\"sweep-" + esc(sweep.name) + "\">\n" + sweep_block(sweep) + "</div>\n";
  return out + "</section>\n";
}

std::string caption_of(const ReportData& data, const Experiment& e) {
  if (!data.claims) return "";
  const auto it = data.claims->captions.find(e.name);
  return it == data.claims->captions.end() ? "" : it->second;
}

std::string experiment_block(const ReportData& data, const Experiment& e) {
  const std::string href = "runs/" + e.name + "/";
  std::string out = "<h3 id=\"" + anchor(e.name) + "\">" + esc(e.name) + "</h3>\n";
  if (const std::string caption = caption_of(data, e); !caption.empty())
    out += "<p class=\"caption\">" + esc(caption) + "</p>\n";
  out += "<p class=\"meta\">" + esc(law_of(e)) + "; " + esc(move_of(e.scenario)) + "; sensor " +
         esc(sensor_of(e.scenario)) + " (1 count = " + number(resolution_um(e), "%g") +
         " um). <a href=\"" + href + "trace.csv\">trace.csv</a>, " + "<a href=\"" + href +
         "summary.json\">summary.json</a>.</p>\n";
  const auto smc = smc_of(e);
  if (smc) out += "<p class=\"design\">Design: " + esc(smc_design(*smc)) + ".</p>\n";
  if (const auto parameters = law_parameters(e); !parameters.empty()) {
    out +=
        "<details><summary>Every parameter of " + esc(law_of(e)) + " (summary.json)</summary><p>";
    for (std::size_t i = 0; i < parameters.size(); ++i)
      out += (i ? ", " : "") + std::string("<code>") + esc(parameters[i].first) + " = " +
             esc(parameters[i].second.dump()) + "</code>";
    out += "</p></details>\n";
  }
  if (!e.result) return out + "<p class=\"fail\">The run failed: " + esc(e.error) + "</p>\n";
  if (const nlohmann::json* metrics = metrics_of(e)) {
    out += "<div class=\"wide\"><table><tr>" + metric_headings() + "</tr><tr>" +
           metric_cells(e, *metrics) + "</tr></table></div>\n";
  }
  out += "<div class=\"plots\">\n";
  const double resolution_m = SensorReadout::resolution_of(e.scenario.axis.sensor);
  for (const auto& plot : experiment_plots(e.result->trace, resolution_m, smc))
    out += figure_html(render_svg(plot), file_stem(e.name, plot.id));
  return out + "</div>\n";
}

}  // namespace

std::vector<const Experiment*> thesis_order(const ReportData& data) {
  std::vector<const Experiment*> order;
  if (data.claims)
    for (const auto& name : data.claims->experiments)
      if (const Experiment* e = find(data, name)) order.push_back(e);
  for (const auto& e : data.experiments)
    if (std::find(order.begin(), order.end(), &e) == order.end()) order.push_back(&e);
  return order;
}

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
  // An A/B pair whose two runs wrote the same trace did not exercise what it switches.
  const SameTraceLookup same_trace = [&data](const std::string& a, const std::string& b) {
    const Experiment* x = find(data, a);
    const Experiment* y = find(data, b);
    return x && y && x->result && y->result &&
           x->result->trace.to_csv() == y->result->trace.to_csv();
  };
  for (const auto& claim : data.claims->claims)
    outcomes.push_back(judge_claim(claim, lookup, same_trace));
  return outcomes;
}

std::string render_report_page(const ReportData& data) {
  std::size_t failed = 0;
  for (const auto& e : data.experiments) failed += e.result ? 0 : 1;
  const double rate = data.experiments_wall_s > 0
                          ? static_cast<double>(data.experiments.size()) / data.experiments_wall_s
                          : 0.0;
  const auto order = thesis_order(data);
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>servopneu report: " +
      esc(data.scenario_dir) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  out += "<h1>servopneu: the thesis's experiments reproduced on the twin</h1>\n";
  out += "<p class=\"meta\">Scenario folder <code>" + esc(data.scenario_dir) +
         "</code>: " + std::to_string(data.experiments.size()) + " experiments (" +
         std::to_string(failed) + " failed to run) in " + number(data.experiments_wall_s, "%.2f") +
         " s on " + std::to_string(data.jobs) + " threads, " + number(rate, "%.1f") +
         " experiments/s. Every plot and table is computed from the runs beside this page "
         "(<code>runs/&lt;name&gt;/trace.csv</code>). Every figure can be saved as SVG or "
         "PNG (the links under it).</p>\n";
  out +=
      "<p><a href=\"#claims\">Claims</a> | <a href=\"#comparison\">Comparison</a> | "
      "<a href=\"#robustness\">Robustness</a> | " +
      std::string(data.law_comparison ? "<a href=\"#law-comparison\">Every law on one grid</a> | "
                                      : "") +
      "<a href=\"#experiments\">Experiments</a></p>\n";
  out += claims_section(data);
  out += comparison_section(order);
  out += robustness_section(data);
  if (data.law_comparison) out += law_comparison_section(*data.law_comparison);
  out +=
      "<section id=\"experiments\">\n<h2>Experiments</h2>\n<p class=\"note\">In the "
      "thesis's order. Phase planes show the unit's own e and e' (what its sliding "
      "variable is computed from) with the sliding line(s) and the layers of the law drawn "
      "in; the views near the target are centred on the final state and show the twin's "
      "true error and rate beside the unit's estimate.</p>\n<p>";
  for (std::size_t i = 0; i < order.size(); ++i)
    out += (i ? " | " : "") + std::string("<a href=\"#") + anchor(order[i]->name) + "\">" +
           esc(order[i]->name) + "</a>";
  out += "</p>\n";
  for (const Experiment* e : order) out += experiment_block(data, *e);
  out += "</section>\n<script>" + std::string(kDownloadScript) + "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace servopneu::sim::report
