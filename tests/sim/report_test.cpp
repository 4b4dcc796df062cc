// The report: SVG plots (well-formed, extremes kept, clipped), the claims file and its
// judging, and the page holding every experiment and the claims table.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>

#include "firmware/control/smc_endgame.hpp"
#include "firmware/control/smc_presets.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "sim/report/claims.hpp"
#include "sim/report/experiment_plots.hpp"
#include "sim/report/figure_html.hpp"
#include "sim/report/heat_map.hpp"
#include "sim/report/law_comparison.hpp"
#include "sim/report/report_build.hpp"
#include "sim/report/report_page.hpp"
#include "sim/report/svg_plot.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::sim::report {
namespace {

namespace fs = std::filesystem;

// Empty if `xml` is well formed: tags nest and close, attribute quotes pair up, every '&'
// starts an entity, no stray '<' or '>' in text.
std::string xml_problem(const std::string& xml) {
  std::vector<std::string> open;
  for (std::size_t i = 0; i < xml.size(); ++i) {
    const char c = xml[i];
    if (c == '<') {
      const std::size_t end = xml.find('>', i);
      if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
      const std::string tag = xml.substr(i + 1, end - i - 1);
      if (tag.find('<') != std::string::npos) return "'<' inside a tag: " + tag;
      if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unpaired quote: " + tag;
      const std::string name =
          tag.substr(tag[0] == '/' ? 1 : 0, tag.find_first_of(" /", 1) - (tag[0] == '/' ? 1 : 0));
      if (name.empty()) return "a tag without a name at " + std::to_string(i);
      if (tag[0] == '/') {
        if (open.empty() || open.back() != name) return "</" + name + "> closes nothing open";
        open.pop_back();
      } else if (tag.back() != '/') {
        open.push_back(name);
      }
      i = end;
    } else if (c == '>') {
      return "stray '>' at " + std::to_string(i);
    } else if (c == '&') {
      static const std::regex entity("^&(amp|lt|gt|quot|#[0-9]+);");
      if (!std::regex_search(xml.substr(i, 8), entity)) return "bare '&' at " + std::to_string(i);
    }
  }
  return open.empty() ? "" : "<" + open.back() + "> never closed";
}

TEST(XmlChecker, CatchesMalformedMarkup) {
  EXPECT_EQ(xml_problem("<svg a=\"1\"><g><line/></g><text>a &amp; b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><g></svg>"), "");
  EXPECT_NE(xml_problem("<svg a=\"1><line/></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a & b</text></svg>"), "");
  EXPECT_NE(xml_problem("<svg><text>a > b</text></svg>"), "");
}

Plot sine_plot() {
  Plot plot;
  plot.title = "Response <x> & \"y_d\"";
  plot.x_label = "t [s]";
  plot.y_label = "x [mm]";
  Series s{"x < 1 & y", {}, {}, "#123456", false};
  for (int i = 0; i < 5000; ++i) {
    s.x.push_back(i * 1e-3);
    s.y.push_back(std::sin(i * 1e-2));
  }
  plot.series.push_back(s);
  s.label = "y_d";
  s.dashed = true;
  for (double& y : s.y) y *= 0.5;
  plot.series.push_back(s);
  return plot;
}

TEST(SvgPlot, IsWellFormedWithEscapedTextAndNoExternalReference) {
  const std::string svg = render_svg(sine_plot());
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("Response &lt;x&gt; &amp; &quot;y_d&quot;"), std::string::npos);
  EXPECT_NE(svg.find("x &lt; 1 &amp; y"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  EXPECT_NE(svg.find("t [s]"), std::string::npos);
  EXPECT_EQ(svg.find("http"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(SvgPlot, EmptyConstantAndNanDataStillRender) {
  Plot plot;
  plot.series.push_back({"flat", {0, 1, 2}, {3, 3, 3}, "#000", false});
  plot.series.push_back({"gap", {0, 1, 2, 3}, {1, NAN, 2, 4}, "#000", false});
  plot.series.push_back({"none", {}, {}, "#000", false});
  plot.x_range = std::pair{2.0, 2.0};  // an empty fixed range is widened, not divided by
  const std::string svg = render_svg(plot);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgPlot, FixedRangesClipEveryLineToThePlotArea) {
  Plot plot = sine_plot();
  plot.x_range = std::pair{1.0, 2.0};
  plot.y_range = std::pair{-0.2, 0.2};
  const std::string svg = render_svg(plot);
  EXPECT_EQ(xml_problem(svg), "");
  // Every polyline coordinate lies inside the plot area (the margins of svg_plot.cpp).
  const std::regex points("points=\"([^\"]*)\"");
  const std::regex pair("(-?[0-9.]+),(-?[0-9.]+)");
  std::size_t count = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), points); it != std::sregex_iterator();
       ++it) {
    const std::string list = (*it)[1];
    for (auto p = std::sregex_iterator(list.begin(), list.end(), pair); p != std::sregex_iterator();
         ++p) {
      const double x = std::stod((*p)[1]), y = std::stod((*p)[2]);
      EXPECT_GE(x, 64 - 0.05);
      EXPECT_LE(x, plot.width_px - 14 + 0.05);
      EXPECT_GE(y, 26 - 0.05);
      EXPECT_LE(y, plot.height_px - 40 + 0.05);
      ++count;
    }
  }
  EXPECT_GT(count, 10u);
}

TEST(Decimation, KeepsEveryExtremeFirstAndLastInOrder) {
  std::vector<double> x, y;
  for (int i = 0; i < 100000; ++i) {
    x.push_back(i);
    y.push_back(std::sin(i * 1e-3) + 1e-3 * ((i * 7919) % 13));
  }
  y[31337] = 50;   // a one-sample spike
  y[77777] = -50;  // and a dip
  const auto kept = decimate_min_max(x, y, 300);
  EXPECT_LE(kept.size(), 6u * 300u);
  EXPECT_EQ(kept.front(), 0u);
  EXPECT_EQ(kept.back(), x.size() - 1);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_EQ(std::adjacent_find(kept.begin(), kept.end()), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), 31337u), kept.end());
  EXPECT_NE(std::find(kept.begin(), kept.end(), 77777u), kept.end());
  // Each bucket's own extremes survive: the kept min and max of y per tenth of the data match.
  for (int part = 0; part < 10; ++part) {
    const std::size_t lo = part * 10000, hi = lo + 10000;
    double kept_min = INFINITY, kept_max = -INFINITY;
    for (const std::size_t i : kept) {
      if (i < lo || i >= hi) continue;
      kept_min = std::min(kept_min, y[i]);
      kept_max = std::max(kept_max, y[i]);
    }
    EXPECT_EQ(kept_min, *std::min_element(y.begin() + lo, y.begin() + hi));
    EXPECT_EQ(kept_max, *std::max_element(y.begin() + lo, y.begin() + hi));
  }
}

TEST(Decimation, KeepsTheExtremesOfBothCoordinatesOfATrajectory) {
  // A phase-plane spiral: x is not monotonic, its extremes must survive as well.
  std::vector<double> x, y;
  for (int i = 0; i < 20000; ++i) {
    const double r = std::exp(-i * 2e-4);
    x.push_back(r * std::cos(i * 0.05));
    y.push_back(r * std::sin(i * 0.05));
  }
  const auto kept = decimate_min_max(x, y, 100);
  double min_x = INFINITY, max_x = -INFINITY;
  for (const std::size_t i : kept) {
    min_x = std::min(min_x, x[i]);
    max_x = std::max(max_x, x[i]);
  }
  EXPECT_EQ(min_x, *std::min_element(x.begin(), x.end()));
  EXPECT_EQ(max_x, *std::max_element(x.begin(), x.end()));
  EXPECT_EQ(decimate_min_max({1, 2, 3}, {1, 2, 3}, 100).size(), 3u);
}

TEST(Ticks, AreRoundNumbersCoveringTheRange) {
  const auto t = nice_ticks(0, 1, 5);
  ASSERT_EQ(t.size(), 6u);
  EXPECT_DOUBLE_EQ(t[1], 0.2);
  EXPECT_DOUBLE_EQ(t[5], 1.0);
  const auto u = nice_ticks(-0.031, 0.072, 6);
  // A span of 0.103 over ~6 ticks: a step of 0.02, multiples of it inside the range.
  ASSERT_EQ(u.size(), 5u);
  EXPECT_NEAR(u.front(), -0.02, 1e-15);
  EXPECT_NEAR(u[1] - u[0], 0.02, 1e-15);
  EXPECT_NEAR(u.back(), 0.06, 1e-15);
  EXPECT_EQ(tick_label(0.2, 0.2), "0.2");
  EXPECT_EQ(tick_label(150, 50), "150");
  EXPECT_EQ(tick_label(-0.005, 0.005), "-0.005");
  EXPECT_TRUE(nice_ticks(1, 1).empty());
}

class ClaimsFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("report_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& text) {
    const auto path = (dir_ / "claims.toml").string();
    std::ofstream(path) << text;
    return path;
  }
  std::string refusal(const std::string& text) {
    try {
      load_claims(write(text));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    ADD_FAILURE() << "accepted:\n" << text;
    return {};
  }
  fs::path dir_;
};

constexpr const char* kClaims = R"(experiments = ["fast", "slow", "absent"]

[[claim]]
id = "accuracy"
text = "within one count"
subject = ["fast", "slow"]
metric = "final_error_counts"
rule = "abs_at_most"
limit = 1

[[claim]]
id = "pnm"
text = "fast keeps the exhaust higher"
subject = "fast"
baseline = "slow"
metric = "min_exhaust_pressure_bar"
rule = "subject_greater"

[[claim]]
id = "stall"
text = "fast settles, absent does not"
[[claim.check]]
subject = "fast"
metric = "settled"
rule = "is_true"
[[claim.check]]
subject = "absent"
metric = "settled"
rule = "is_false"

[[claim]]
id = "overshoot"
text = "overshoot below 0.5 mm"
subject = ["fast", "slow"]
metric = "overshoot_mm"
rule = "below"
limit = 0.5
)";

TEST_F(ClaimsFileTest, ParsesClaimsWithInlineAndListedChecks) {
  const auto file = load_claims(write(kClaims));
  ASSERT_EQ(file.claims.size(), 4u);
  EXPECT_EQ(file.experiments.size(), 3u);
  EXPECT_EQ(file.claims[0].checks[0].subjects.size(), 2u);
  EXPECT_EQ(file.claims[1].checks[0].baseline, "slow");
  EXPECT_EQ(file.claims[2].checks.size(), 2u);
  EXPECT_DOUBLE_EQ(file.claims[3].checks[0].limit, 0.5);
}

TEST_F(ClaimsFileTest, RefusesUnknownRulesMetricsAndMissingFieldsWithTheLine) {
  const std::string head = "[[claim]]\nid = \"a\"\ntext = \"b\"\nsubject = \"s\"\n";
  std::string m = refusal(head + "metric = \"final_error_counts\"\nrule = \"roughly\"\n");
  EXPECT_NE(m.find("claims.toml:1"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown rule 'roughly'"), std::string::npos) << m;
  m = refusal(head + "metric = \"accuracy\"\nrule = \"below\"\nlimit = 1\n");
  EXPECT_NE(m.find("unknown metric 'accuracy'"), std::string::npos) << m;
  m = refusal(head + "metric = \"overshoot_mm\"\nrule = \"below\"\n");
  EXPECT_NE(m.find("needs limit"), std::string::npos) << m;
  m = refusal(head + "metric = \"overshoot_mm\"\nrule = \"subject_less\"\n");
  EXPECT_NE(m.find("baseline"), std::string::npos) << m;
  m = refusal(head + "metric = \"overshoot_mm\"\nrule = \"below\"\nlimit = 1\nlimt = 2\n");
  EXPECT_NE(m.find("unknown claim field 'limt'"), std::string::npos) << m;
  m = refusal("[[claim]]\nid = \"a\"\ntext = \"b\"\n");
  EXPECT_NE(m.find("nothing to check"), std::string::npos) << m;
}

// Synthetic runs whose metrics are known: "fast" meets every claim, "slow" misses some.
Experiment synthetic_experiment(const std::string& name, double final_counts, double overshoot,
                                double exhaust_bar, bool settled) {
  Experiment e;
  e.name = name;
  e.path = name + ".toml";
  e.scenario.closed_loop = true;
  // A sliding mode law, whatever the unit's default, so the page draws its lines.
  e.scenario.controller.unit.law_kind = fw::control::LawKind::smc;
  Trace trace({"t_s", "x_m", "v_m_s", "x_meas_m", "y_d_m", "y_d_dot_m_s", "u_law", "u", "e_m",
               "e_dot_m_s", "pa_pa", "pb_pa"});
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.002;
    const double y_d = t < 0.1 ? 0.1 : 0.15;
    const double x = t < 0.1 ? 0.1 : 0.15 - 0.05 * std::exp(-(t - 0.1) / 0.05);
    const double v = t < 0.1 ? 0.0 : std::exp(-(t - 0.1) / 0.05);
    const double u = std::tanh(100 * (y_d - x));
    // The exhausting chamber as the metric says (so two runs with other metrics have other
    // traces: an A/B pair of identical traces is "not exercised").
    trace.add_row({t, x, v, x, y_d, 0.0, u, u, y_d - x, -v, 4e5, (exhaust_bar + 1.0) * 1e5});
  }
  nlohmann::json metrics = {{"final_error_mm", final_counts * 0.01},
                            {"final_error_counts", final_counts},
                            {"overshoot_mm", overshoot},
                            {"rise_time_s", 0.11},
                            {"settling_time_s", settled ? nlohmann::json(0.4) : nlohmann::json()},
                            {"settled", settled},
                            {"hold_peak_to_peak_mm", 0.0},
                            {"valve_reversals_per_s", 0.0},
                            {"min_exhaust_pressure_bar", exhaust_bar},
                            {"air_consumption_nl", 0.2},
                            {"max_abs_u", 1.0}};
  e.result = RunResult{std::move(trace), {{"metrics", metrics}}};
  return e;
}

TEST_F(ClaimsFileTest, JudgesFromTheMetricsAndSaysWhatIsMissing) {
  ReportData data;
  data.scenario_dir = "scenarios/x";
  data.claims = load_claims(write(kClaims));
  data.experiments.push_back(synthetic_experiment("fast", 0, 0.1, 2.5, true));
  data.experiments.push_back(synthetic_experiment("slow", 3, 0.7, 1.2, false));
  const auto outcomes = judge_claims(data);
  ASSERT_EQ(outcomes.size(), 4u);
  // Claims made for two configurations: fast holds, slow does not; one failure does not
  // hide the configuration that holds.
  EXPECT_EQ(outcomes[0].verdict, Verdict::partly_reproduces);  // slow: 3 counts
  EXPECT_EQ(outcomes[0].configurations, 2u);
  EXPECT_EQ(outcomes[0].configurations_holding, 1u);
  ASSERT_EQ(outcomes[0].subjects.size(), 2u);
  EXPECT_EQ(outcomes[0].subjects[0].subject, "fast");
  EXPECT_EQ(outcomes[0].subjects[0].holds, std::optional<bool>(true));
  EXPECT_EQ(outcomes[0].subjects[1].holds, std::optional<bool>(false));
  // The count as a length: 3 counts of 10 um.
  EXPECT_NE(outcomes[0].subjects[1].evidence.find("(30 um)"), std::string::npos)
      << outcomes[0].subjects[1].evidence;
  EXPECT_EQ(outcomes[1].verdict, Verdict::reproduces);         // 2.5 bar > 1.2 bar
  EXPECT_EQ(outcomes[2].verdict, Verdict::not_judged);         // "absent" is missing
  EXPECT_EQ(outcomes[3].verdict, Verdict::partly_reproduces);  // slow: 0.7 mm
  ASSERT_EQ(outcomes[1].evidence.size(), 1u);
  EXPECT_NE(outcomes[1].evidence[0].find("2.5"), std::string::npos) << outcomes[1].evidence[0];
  EXPECT_NE(outcomes[1].evidence[0].find("1.2"), std::string::npos) << outcomes[1].evidence[0];
  EXPECT_NE(outcomes[2].evidence[1].find("missing"), std::string::npos);

  // A failing check decides even when another cannot be judged.
  data.experiments[0] = synthetic_experiment("fast", 0, 0.1, 2.5, false);
  EXPECT_EQ(judge_claims(data)[2].verdict, Verdict::does_not_reproduce);
  // Every configuration failing is not "partly".
  data.experiments[0] = synthetic_experiment("fast", 2, 0.9, 2.5, true);
  EXPECT_EQ(judge_claims(data)[0].verdict, Verdict::does_not_reproduce);
  EXPECT_EQ(judge_claims(data)[0].configurations_holding, 0u);
}

// An A/B pair whose two runs wrote the same trace did not exercise what it switches: the
// check is "not exercised", whatever the metrics (which cannot differ in a real run); the
// claims against a limit are judged as before.
TEST_F(ClaimsFileTest, AnABPairWithIdenticalTracesIsNotExercised) {
  ReportData data;
  data.claims = load_claims(write(kClaims));
  data.experiments.push_back(synthetic_experiment("fast", 0, 0.1, 2.5, true));
  data.experiments.push_back(synthetic_experiment("slow", 3, 0.7, 1.2, false));
  EXPECT_EQ(judge_claims(data)[1].verdict, Verdict::reproduces);  // other traces: judged
  data.experiments[1].result->trace = data.experiments[0].result->trace;
  const auto outcomes = judge_claims(data);
  EXPECT_EQ(outcomes[1].verdict, Verdict::not_exercised);
  ASSERT_EQ(outcomes[1].subjects.size(), 1u);
  EXPECT_FALSE(outcomes[1].subjects[0].exercised);
  EXPECT_FALSE(outcomes[1].subjects[0].holds.has_value());
  EXPECT_NE(outcomes[1].subjects[0].evidence.find("not exercised"), std::string::npos)
      << outcomes[1].subjects[0].evidence;
  EXPECT_EQ(outcomes[0].verdict, Verdict::partly_reproduces);  // a limit, not a pair
  EXPECT_STREQ(verdict_text(Verdict::not_exercised), "not exercised");
  // Without a trace lookup the pair is judged on its figures.
  const auto metrics = [&data](const std::string& name, std::string*) -> const nlohmann::json* {
    for (const auto& e : data.experiments)
      if (e.name == name) return &e.result->summary["metrics"];
    return nullptr;
  };
  EXPECT_EQ(judge_claim(data.claims->claims[1], metrics).verdict, Verdict::reproduces);
  // The page and claims.json say so.
  const std::string page = render_report_page(data);
  EXPECT_NE(page.find("class=\"not-exercised\">not exercised<"), std::string::npos);
  EXPECT_EQ(claims_json(data)[1]["verdict"], "not exercised");
  EXPECT_EQ(claims_json(data)[1]["subjects"][0]["exercised"], false);
}

TEST_F(ClaimsFileTest, PageHoldsEveryExperimentTheClaimsAndTheComparison) {
  ReportData data;
  data.scenario_dir = "scenarios/x";
  data.claims = load_claims(write(kClaims));
  data.experiments.push_back(synthetic_experiment("fast", 0, 0.1, 2.5, true));
  data.experiments.push_back(synthetic_experiment("slow", 3, 0.7, 1.2, false));
  Experiment broken;
  broken.name = "broken";
  broken.scenario.closed_loop = true;
  broken.error = "the twin diverged";
  data.experiments.push_back(broken);
  data.experiments_wall_s = 0.5;
  data.jobs = 2;
  const std::string page = render_report_page(data);

  EXPECT_EQ(page.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_EQ(page.find("http:"), std::string::npos);
  EXPECT_EQ(page.find("https:"), std::string::npos);
  // One inline script (the PNG downloads), nothing loaded.
  EXPECT_EQ(page.find("<script"), page.rfind("<script"));
  EXPECT_NE(page.find("<script>"), std::string::npos);
  EXPECT_EQ(page.find(" src="), std::string::npos);
  for (const char* id : {"exp-fast", "exp-slow", "exp-broken"})
    EXPECT_NE(page.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  for (const char* claim : {"accuracy", "pnm", "stall", "overshoot"})
    EXPECT_NE(page.find(std::string("<b>") + claim + "</b>"), std::string::npos) << claim;
  EXPECT_NE(page.find("does not reproduce"), std::string::npos);
  EXPECT_NE(page.find(">reproduces<"), std::string::npos);
  EXPECT_NE(page.find("not judged"), std::string::npos);
  EXPECT_NE(page.find("<code>absent.toml</code>"), std::string::npos);  // said plainly
  EXPECT_NE(page.find("the twin diverged"), std::string::npos);
  EXPECT_NE(page.find("runs/fast/trace.csv"), std::string::npos);
  // Time response, valve, s(t), phase plane, zoomed phase plane, error, pressures for each
  // run (a sliding mode law), and the two overlays of all laws on the move.
  std::size_t plots = 0;
  for (std::size_t at = page.find("<svg"); at != std::string::npos; at = page.find("<svg", at + 1))
    ++plots;
  EXPECT_EQ(plots, 2u * 7u + 2u);
  // Every figure downloads: an SVG data link and a PNG link per plot.
  std::size_t svg_links = 0, png_links = 0;
  for (std::size_t at = page.find("class=\"svg\" download="); at != std::string::npos;
       at = page.find("class=\"svg\" download=", at + 1))
    ++svg_links;
  for (std::size_t at = page.find("class=\"png\""); at != std::string::npos;
       at = page.find("class=\"png\"", at + 1))
    ++png_links;
  EXPECT_EQ(svg_links, plots);
  EXPECT_EQ(png_links, plots);
  EXPECT_NE(page.find("href=\"data:image/svg+xml;charset=utf-8,%3Csvg "
                      "xmlns=%22http%3A//www.w3.org/2000/svg%22"),
            std::string::npos);
  // The final error in um beside the counts: slow ends 3 counts = 30 um off.
  EXPECT_NE(page.find("<th>final error [um]</th><th>1 count [um]</th>"), std::string::npos);
  EXPECT_NE(
      page.find("<td class=\"num\">3</td><td class=\"num\">30.0</td><td class=\"num\">10</td>"),
      std::string::npos);
  EXPECT_NE(page.find("partly reproduces"), std::string::npos);
  EXPECT_NE(page.find("1 of 2 configurations hold"), std::string::npos);
  EXPECT_NE(page.find("All laws on"), std::string::npos);
  // Each plot is well formed XML on its own.
  for (std::size_t at = page.find("<svg"); at != std::string::npos;
       at = page.find("<svg", at + 1)) {
    const std::size_t end = page.find("</svg>", at) + 6;
    EXPECT_EQ(xml_problem(page.substr(at, end - at)), "");
  }
  EXPECT_NE(page.find("Time response"), std::string::npos);
  EXPECT_NE(page.find("Phase plane near the target"), std::string::npos);
  EXPECT_NE(page.find("Chamber pressures"), std::string::npos);
  EXPECT_NE(page.find("Error near the target"), std::string::npos);
}

// The series of `plot` whose label starts with `prefix`, or nullptr.
const Series* series_of(const Plot& plot, const std::string& prefix) {
  for (const auto& s : plot.series)
    if (s.label.rfind(prefix, 0) == 0) return &s;
  return nullptr;
}

const Plot* plot_of(const std::vector<Plot>& plots, const std::string& id) {
  for (const auto& p : plots)
    if (p.id == id) return &p;
  return nullptr;
}

TEST(ExperimentPlots, PhasePlanesDrawTheSlidingLinesSwitchingAtEkAndTheLayers) {
  const auto smc = fw::control::smc_preset<float>(fw::control::SmcConfig::fig9_10);
  const Experiment e = synthetic_experiment("fig9_10", 0, 0.1, 2.5, true);
  const auto plots = experiment_plots(e.result->trace, 10e-6, smc);
  const Plot* phase = plot_of(plots, "phase_plane");
  ASSERT_NE(phase, nullptr);
  const Series* line = series_of(*phase, "sliding lines s = 0");
  ASSERT_NE(line, nullptr);
  EXPECT_TRUE(line->guide);
  // Each straight piece has the slope -1/lambda of the firmware's surface there: lambda2
  // beyond e_k, lambda1 within it (the synthetic error runs from 50 mm to 0).
  const double e_k_mm = smc.surface.e_k_m * 1e3;
  std::size_t far = 0, near = 0;
  for (std::size_t i = 0; i + 1 < line->x.size(); ++i) {
    if (!std::isfinite(line->x[i]) || !std::isfinite(line->x[i + 1])) continue;
    const double slope = (line->y[i + 1] - line->y[i]) / (line->x[i + 1] - line->x[i]);
    const double mid_mm = (line->x[i] + line->x[i + 1]) / 2;
    const bool beyond = std::abs(mid_mm) > e_k_mm;
    const double lambda_s = beyond ? smc.surface.lambda2_far_s : smc.surface.lambda1_near_s;
    EXPECT_NEAR(slope, -1.0 / lambda_s, 1e-3) << "piece around e = " << mid_mm << " mm";
    (beyond ? far : near) += 1;
  }
  EXPECT_GE(far, 1u);
  EXPECT_EQ(near, 1u);
  EXPECT_NE(series_of(*phase, "switch of lines e = +-e_k"), nullptr);
  EXPECT_NE(series_of(*phase, "boundary layer s = +-s_k"), nullptr);
  EXPECT_NE(series_of(*phase, "accel. correction +-s_a"), nullptr);
  // The guides leave the range to the data: the 170 mm layer does not zoom the plane out.
  ASSERT_TRUE(phase->x_range.has_value());
  EXPECT_LT(phase->x_range->second, 60.0);
  const Plot* zoom = plot_of(plots, "phase_plane_near_target");
  ASSERT_NE(zoom, nullptr);
  EXPECT_NE(series_of(*zoom, "sliding lines s = 0"), nullptr);
  EXPECT_NE(series_of(*zoom, "true (y_d - x"), nullptr);
  EXPECT_NE(series_of(*zoom, "unit's estimate"), nullptr);
  // s(t) is the firmware's surface on the unit's e and e'.
  const Plot* s = plot_of(plots, "sliding_variable");
  ASSERT_NE(s, nullptr);
  const Series* s_series = series_of(*s, "s");
  ASSERT_NE(s_series, nullptr);
  const auto e_m = e.result->trace.column("e_m");
  const auto e_dot = e.result->trace.column("e_dot_m_s");
  for (const std::size_t i : {0u, 60u, 200u}) {
    const float expected =
        fw::control::surface(smc.surface, static_cast<float>(e_m[i]), static_cast<float>(e_dot[i]));
    EXPECT_DOUBLE_EQ(s_series->y[i], 1e3 * static_cast<double>(expected));
  }
  // u_law beside u.
  const Plot* command = plot_of(plots, "valve_command");
  ASSERT_NE(command, nullptr);
  EXPECT_NE(series_of(*command, "u_law"), nullptr);
  EXPECT_NE(series_of(*command, "u (to the valve)"), nullptr);
  // Drawn on the page.
  const std::string svg = render_svg(*phase);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find("sliding lines s = 0 (lambda2 = 0.05 s, lambda1 = 0.16 s)"),
            std::string::npos);
  // A law that is not sliding mode gets no lines and no s(t).
  const auto pid_plots = experiment_plots(e.result->trace, 10e-6, std::nullopt);
  EXPECT_EQ(plot_of(pid_plots, "sliding_variable"), nullptr);
  EXPECT_EQ(series_of(*plot_of(pid_plots, "phase_plane"), "sliding"), nullptr);
}

// With 1 um counts the run ends 40 counts short: outside a fixed +-25 counts window.
TEST(ExperimentPlots, ZoomViewsAreCentredOnTheFinalStateAndHoldTheTarget) {
  Trace trace({"t_s", "x_m", "v_m_s", "y_d_m", "y_d_dot_m_s", "u_law", "u", "e_m", "e_dot_m_s",
               "pa_pa", "pb_pa"});
  const double final_error_m = 40e-6;
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.002;
    const double y_d = 0.15;
    const double x = y_d - final_error_m - 0.01 * std::exp(-t / 0.05);
    const double v = 0.2 * std::exp(-t / 0.05);
    trace.add_row({t, x, v, y_d, 0.0, 0.1, 0.1, y_d - x, -v, 4e5, 3e5});
  }
  const auto plots = experiment_plots(trace, 1e-6, std::nullopt);
  const double final_mm = final_error_m * 1e3;
  for (const char* id : {"phase_plane_near_target", "error_near_target"}) {
    const Plot* p = plot_of(plots, id);
    ASSERT_NE(p, nullptr) << id;
    const auto range = std::string(id) == "error_near_target" ? p->y_range : p->x_range;
    ASSERT_TRUE(range.has_value()) << id;
    EXPECT_LT(range->first, final_mm) << id;
    EXPECT_GT(range->second, final_mm) << id;
    EXPECT_LT(range->first, 0.0) << id << ": the target stays in view";
    EXPECT_NEAR((range->first + range->second) / 2, final_mm, 1e-6) << id;
    // No wider than needed: the window or the final error plus a margin.
    EXPECT_LE(range->second - range->first, 2 * 1.1 * final_mm + 1e-6) << id;
  }
  const auto r = zoom_range(0.001, 0.25);
  EXPECT_DOUBLE_EQ(r.first, 0.001 - 0.25);
  EXPECT_DOUBLE_EQ(r.second, 0.001 + 0.25);
}

SweepResult synthetic_sweep() {
  SweepResult sweep;
  sweep.grid.file = "grid.toml";
  sweep.grid.axes = {{"step_mm", "grid.toml:3", {"1.0", "20.0"}},
                     {"axis.payload_kg", "grid.toml:4", {"0.0", "5.0"}},
                     {"axis.inclination_deg", "grid.toml:5", {"0.0"}}};
  for (std::size_t i = 0; i < 4; ++i) {
    SweepPoint point;
    point.index = i;
    point.values = {i / 2 ? "20.0" : "1.0", i % 2 ? "5.0" : "0.0", "0.0"};
    sweep.points.push_back(point);
    SweepRun run;
    const bool settled = i != 3;
    run.metrics = {{"final_error_mm", 0.0},
                   {"final_error_counts", settled ? 0 : 4},
                   {"overshoot_mm", 0.1},
                   {"settling_time_s", settled ? nlohmann::json(0.1 * (i + 1)) : nlohmann::json()},
                   {"settled", settled}};
    run.failure = settled ? "" : "final error 4 counts; not settled";
    sweep.runs.push_back(run);
  }
  return sweep;
}

TEST(HeatMaps, PassRateOverTwoGridKeysWithTheRunsOfEachCell) {
  const SweepResult sweep = synthetic_sweep();
  const auto pairs = heat_map_pairs(sweep.grid);
  // The step against the payload; the single-valued inclination does not vary.
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(std::string("step_mm"), std::string("axis.payload_kg")));
  const auto map = pass_rate_map(sweep, "step_mm", "axis.payload_kg");
  ASSERT_TRUE(map.has_value());
  ASSERT_EQ(map->cells.size(), 2u);
  EXPECT_EQ(map->cells[0][0].passed, 1u);  // payload 0, step 1
  EXPECT_EQ(map->cells[1][1].passed, 0u);  // payload 5, step 20: the failing point
  EXPECT_EQ(map->cells[1][1].runs, 1u);
  EXPECT_FALSE(pass_rate_map(sweep, "step_mm", "no.such_key").has_value());
  const std::string svg = render_heat_map(*map);
  EXPECT_EQ(xml_problem(svg), "");
  EXPECT_NE(svg.find(">100 (1)</text>"), std::string::npos);
  EXPECT_NE(svg.find(">0 (1)</text>"), std::string::npos);
}

TEST(RobustnessSection, ShowsHeatMapsAndSettlingOverTheSettledRuns) {
  ReportData data;
  data.scenario_dir = "scenarios/x";
  data.experiments.push_back(synthetic_experiment("fast", 0, 0.1, 2.5, true));
  SweepSection section;
  section.name = "grid";
  section.result = synthetic_sweep();
  section.summary = sweep_summary(section.result);
  data.sweeps.push_back(section);
  const std::string page = render_report_page(data);
  EXPECT_NE(page.find("<title>Pass rate: step_mm x axis.payload_kg</title>"), std::string::npos);
  // Settling times 0.1, 0.2, 0.3 s of the 3 runs that settled; one never did.
  EXPECT_NE(page.find("settling_time_s over the settled runs (1 never settled)</td>"
                      "<td class=\"num\">0.2</td><td class=\"num\">0.28</td>"
                      "<td class=\"num\">0.29</td><td class=\"num\">0.3</td>"),
            std::string::npos);
  EXPECT_NE(page.find("counts as infinitely slow"), std::string::npos);
}

TEST_F(ClaimsFileTest, ExperimentsComeInTheThesissOrderWithTheirCaptions) {
  const std::string text = std::string(kClaims).replace(
      0, std::string("experiments = [\"fast\", \"slow\", \"absent\"]").size(),
      "experiments = [\"slow\", \"fast\", \"absent\"]\n[captions]\nslow = \"Fig. 1. The slow "
      "one & its <caption>.\"\nfast = \"Fig. 2. The fast one.\"\n");
  ReportData data;
  data.scenario_dir = "scenarios/x";
  data.claims = load_claims(write(text));
  EXPECT_EQ(data.claims->captions.at("slow"), "Fig. 1. The slow one & its <caption>.");
  data.experiments.push_back(synthetic_experiment("extra", 0, 0.1, 2.5, true));
  data.experiments.push_back(synthetic_experiment("fast", 0, 0.1, 2.5, true));
  data.experiments.push_back(synthetic_experiment("slow", 3, 0.7, 1.2, false));
  const auto order = thesis_order(data);
  ASSERT_EQ(order.size(), 3u);
  EXPECT_EQ(order[0]->name, "slow");
  EXPECT_EQ(order[1]->name, "fast");
  EXPECT_EQ(order[2]->name, "extra");  // not in the list: after it
  const std::string page = render_report_page(data);
  const auto slow = page.find("<h3 id=\"exp-slow\">");
  const auto fast = page.find("<h3 id=\"exp-fast\">");
  const auto extra = page.find("<h3 id=\"exp-extra\">");
  ASSERT_NE(slow, std::string::npos);
  EXPECT_LT(slow, fast);
  EXPECT_LT(fast, extra);
  const auto caption =
      page.find("<p class=\"caption\">Fig. 1. The slow one &amp; its &lt;caption&gt;.</p>");
  EXPECT_GT(caption, slow);
  EXPECT_LT(caption, fast);
  // A caption for an experiment the list does not name is refused.
  const std::string m = refusal(std::string(kClaims) + "\n[captions]\nnobody = \"x\"\n");
  EXPECT_NE(m.find("[captions] nobody"), std::string::npos) << m;
}

TEST(FigureDownloads, TheSvgLinkHoldsTheStandaloneSvg) {
  const std::string svg = render_svg(sine_plot());
  const std::string url = svg_data_url(svg);
  const std::string head = "data:image/svg+xml;charset=utf-8,";
  ASSERT_EQ(url.rfind(head, 0), 0u);
  // Nothing the attribute or the URL would read differently.
  for (const char c : {'"', '<', '>', '#', '&', '\n'})
    EXPECT_EQ(url.find(c), std::string::npos) << c;
  std::string decoded;
  for (std::size_t i = head.size(); i < url.size(); ++i) {
    if (url[i] == '%') {
      decoded += static_cast<char>(std::stoi(url.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      decoded += url[i];
    }
  }
  EXPECT_EQ(decoded.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\"", 0), 0u);
  EXPECT_EQ(decoded.substr(decoded.find(" class=")), svg.substr(4));
  const std::string figure = figure_html(svg, "fig9_10-phase_plane", "A caption.");
  EXPECT_NE(figure.find("download=\"fig9_10-phase_plane.svg\""), std::string::npos);
  EXPECT_NE(figure.find("data-file=\"fig9_10-phase_plane.png\""), std::string::npos);
  EXPECT_NE(figure.find("A caption."), std::string::npos);
}

// ---------------------------------------------------------------- every law on one grid
class LawComparisonTest : public ClaimsFileTest {
 protected:
  // Two short Profile Position moves from the product grids' base: every row runs twice.
  std::string tiny_grid() {
    const auto path = (dir_ / "compare.toml").string();
    std::ofstream(path) << "[sweep]\nbase = \"" SERVOPNEU_SOURCE_DIR
                           "/scenarios/robustness/base/product_move.toml\"\n[grid]\n"
                           "step_mm = [-0.5, 2.0]\n\"run.duration_s\" = [0.6]\n";
    return path;
  }
};

// Every law choice of the unit and one ablation row per product law part, each switched
// from the value the product law runs with on the grid's base.
TEST_F(LawComparisonTest, HasARowForEveryLawAndEachAblation) {
  const Grid grid = load_grid(tiny_grid());
  const auto variants = law_comparison_variants(grid);
  ASSERT_EQ(variants.size(), fw::control::kLawChoiceCount + product_ablation_parts().size());
  for (std::size_t i = 0; i < fw::control::kLawChoiceCount; ++i) {
    EXPECT_EQ(variants[i].law, fw::control::choice_name(fw::control::law_choice(i)));
    EXPECT_TRUE(variants[i].overrides.empty());
  }
  const Scenario base = load_scenario(grid.base_path, {"controller.law=\"product_smc\""});
  for (std::size_t k = 0; k < product_ablation_parts().size(); ++k) {
    const auto& part = product_ablation_parts()[k];
    const auto& row = variants[fw::control::kLawChoiceCount + k];
    const bool on = !ablation_part_off(
        part, fw::unit::parameter_named<float>(part.object)->get(base.controller.unit));
    EXPECT_EQ(row.law, "product_smc");
    ASSERT_EQ(row.overrides.size(), 1u);
    EXPECT_EQ(row.overrides[0], std::string("controller.") + part.object + "=" +
                                    (on ? ablation_off_value(part) : ablation_on_value(part)));
    EXPECT_NE(row.label.find(on ? " off" : " on"), std::string::npos) << row.label;
  }
}

// A threshold's row is off at the default of the value it replaced and on at its own default,
// both read from the firmware's parameters (a changed default changes the row).
TEST(LawComparisonParts, TheOwnBrakeSpeedRowIsOffAtTheRestSpeedAndOnAtItsOwnDefault) {
  const auto& parts = product_ablation_parts();
  const auto brake = std::find_if(parts.begin(), parts.end(), [](const AblationPart& part) {
    return std::string(part.object) == "product_smc.endgame.brake_speed";
  });
  ASSERT_NE(brake, parts.end());
  const fw::control::EndgameParams<float> endgame{};
  EXPECT_EQ(std::stof(ablation_off_value(*brake)), endgame.rest_speed_m_s);
  EXPECT_EQ(std::stof(ablation_on_value(*brake)), endgame.brake_speed_m_s);
  EXPECT_EQ(ablation_off_value(*brake), "0.002");  // the shortest text of the f32
  EXPECT_TRUE(ablation_part_off(*brake, endgame.rest_speed_m_s));
  EXPECT_FALSE(ablation_part_off(*brake, endgame.brake_speed_m_s));
  // A switch's row: off at 0, on at 1.
  EXPECT_EQ(ablation_off_value(parts.front()), "0");
  EXPECT_EQ(ablation_on_value(parts.front()), "1");
  EXPECT_TRUE(ablation_part_off(parts.front(), 0.0));
}

// The figures are the runs' own: recomputed here from each row's runs, and the page's and
// the CSV's rows hold them.
TEST_F(LawComparisonTest, FiguresAreRecomputedFromTheRunsAndEveryRowIsShown) {
  const auto comparison = run_law_comparison(prepare_law_comparison(tiny_grid()), 2);
  ASSERT_EQ(comparison.rows.size(), fw::control::kLawChoiceCount + product_ablation_parts().size());
  EXPECT_EQ(comparison.points, 2u);
  const std::string page = law_comparison_section(comparison);
  const std::string csv = law_comparison_csv(comparison);
  EXPECT_EQ(xml_problem(page), "");
  EXPECT_NE(page.find("compare.toml"), std::string::npos);  // it names its grid
  EXPECT_NE(page.find("docs/control.md"), std::string::npos);
  std::size_t passes_seen = 0;
  for (const auto& row : comparison.rows) {
    const auto& runs = row.result.runs;
    ASSERT_EQ(runs.size(), 2u) << row.variant.label;
    std::size_t passed = 0, within = 0;
    std::vector<double> overshoot, error;
    for (const auto& run : runs) {
      ASSERT_FALSE(run.run_error) << row.variant.label << ": " << run.failure;
      passed += run.failure.empty() ? 1 : 0;
      within += std::abs(run.metrics["final_error_counts"].get<double>()) <= 1 ? 1 : 0;
      overshoot.push_back(run.metrics["overshoot_mm"].get<double>());
      error.push_back(std::abs(run.metrics["final_error_mm"].get<double>()));
    }
    passes_seen += passed;
    EXPECT_EQ(row.figures.passed, passed) << row.variant.label;
    EXPECT_EQ(row.figures.within_one_count, within) << row.variant.label;
    // Two samples: p95 lies 95 % of the way from the smaller to the larger.
    const auto p95 = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[0] + 0.95 * (v[1] - v[0]);
    };
    EXPECT_NEAR(row.figures.overshoot_p95_mm.get<double>(), p95(overshoot), 1e-12);
    EXPECT_NEAR(row.figures.abs_final_error_p95_mm.get<double>(), p95(error), 1e-12);
    char cells[160];
    std::snprintf(cells, sizeof cells,
                  "<tr><td>%s</td><td>%.1f %%</td><td>%.1f %%</td><td>%.3f</td>",
                  row.variant.label.c_str(), 50.0 * static_cast<double>(passed),
                  50.0 * static_cast<double>(within), p95(overshoot));
    EXPECT_NE(page.find(cells), std::string::npos) << cells;
    EXPECT_NE(csv.find("\n" + csv_field(row.variant.label) + ","), std::string::npos)
        << row.variant.label;
  }
  EXPECT_GT(passes_seen, 0u);  // the grid is not one where every law fails
}

}  // namespace
}  // namespace servopneu::sim::report
