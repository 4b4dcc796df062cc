// The report: SVG plots (well-formed, extremes kept, clipped), the claims file and its
// judging, and the page holding every experiment and the claims table.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>

#include "sim/report/claims.hpp"
#include "sim/report/experiment_plots.hpp"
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
  Trace trace({"t_s", "x_m", "x_meas_m", "y_d_m", "u", "e_m", "e_dot_m_s", "pa_pa", "pb_pa"});
  for (int k = 0; k < 500; ++k) {
    const double t = k * 0.002;
    const double y_d = t < 0.1 ? 0.1 : 0.15;
    const double x = t < 0.1 ? 0.1 : 0.15 - 0.05 * std::exp(-(t - 0.1) / 0.05);
    const double v = t < 0.1 ? 0.0 : std::exp(-(t - 0.1) / 0.05);
    trace.add_row({t, x, x, y_d, std::tanh(100 * (y_d - x)), y_d - x, -v, 4e5, 3e5});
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
  EXPECT_EQ(outcomes[0].verdict, Verdict::does_not_reproduce);  // slow: 3 counts
  EXPECT_EQ(outcomes[1].verdict, Verdict::reproduces);          // 2.5 bar > 1.2 bar
  EXPECT_EQ(outcomes[2].verdict, Verdict::not_judged);          // "absent" is missing
  EXPECT_EQ(outcomes[3].verdict, Verdict::does_not_reproduce);  // slow: 0.7 mm
  ASSERT_EQ(outcomes[1].evidence.size(), 1u);
  EXPECT_NE(outcomes[1].evidence[0].find("2.5"), std::string::npos) << outcomes[1].evidence[0];
  EXPECT_NE(outcomes[1].evidence[0].find("1.2"), std::string::npos) << outcomes[1].evidence[0];
  EXPECT_NE(outcomes[2].evidence[1].find("missing"), std::string::npos);

  // A failing check decides even when another cannot be judged.
  data.experiments[0] = synthetic_experiment("fast", 0, 0.1, 2.5, false);
  EXPECT_EQ(judge_claims(data)[2].verdict, Verdict::does_not_reproduce);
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
  EXPECT_EQ(page.find("<script"), std::string::npos);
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
  // Time response, valve, phase plane, zoomed phase plane, error, pressures for each run.
  std::size_t plots = 0;
  for (std::size_t at = page.find("<svg"); at != std::string::npos; at = page.find("<svg", at + 1))
    ++plots;
  EXPECT_EQ(plots, 2u * 6u);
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

}  // namespace
}  // namespace servopneu::sim::report
