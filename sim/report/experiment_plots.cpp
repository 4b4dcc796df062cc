#include "sim/report/experiment_plots.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>

#include "sim/sweep.hpp"

namespace servopneu::sim::report {

namespace {

constexpr const char* kBlue = "#1f5fa8";
constexpr const char* kOrange = "#d9731a";
constexpr const char* kGreen = "#2a8a3a";
constexpr const char* kRed = "#b8312f";
constexpr const char* kGrey = "#8c8c8c";
constexpr const char* kLine = "#111111";
constexpr const char* kOuterLayer = "#9a7b2f";
constexpr const char* kInnerLayer = "#9b59b6";
constexpr const char* kAccelLayer = "#d6457a";

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has_column(const Trace& trace, const char* name) {
  const auto& columns = trace.columns();
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

std::string mm_text(double m) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g mm", m * 1e3);
  return buffer;
}

Plot pressures(const std::vector<double>& t, const Trace& trace) {
  Plot p;
  p.id = "pressures";
  p.title = "Chamber pressures";
  p.x_label = "t [s]";
  p.y_label = "p [bar abs]";
  p.series.push_back({"p_A", t, scaled(trace.column("pa_pa"), 1e-5), kRed, false});
  p.series.push_back({"p_B", t, scaled(trace.column("pb_pa"), 1e-5), kGreen, false});
  return p;
}

// The layers of the law as (label, half-width in m, colour), widest first.
struct Layer {
  std::string label;
  double width_m;
  const char* color;
};

std::vector<Layer> layers_of(const SmcParams& smc) {
  using fw::control::ReachingKind;
  std::vector<Layer> layers;
  const auto& r = smc.reaching;
  switch (r.kind) {
    case ReachingKind::switching:
      break;
    case ReachingKind::boundary_layer:
    case ReachingKind::modified_boundary_layer:
      layers.push_back({"boundary layer s = +-s_k = " + mm_text(r.s_k_m), r.s_k_m, kOuterLayer});
      break;
    case ReachingKind::double_modified_boundary_layer:
      layers.push_back({"outer layer +-s_k2 = " + mm_text(r.s_k2_m), r.s_k2_m, kOuterLayer});
      layers.push_back({"inner layer +-s_k1 = " + mm_text(r.s_k1_m), r.s_k1_m, kInnerLayer});
      break;
  }
  if (smc.accel.enabled)
    layers.push_back(
        {"accel. correction +-s_a = " + mm_text(smc.accel.s_a_m), smc.accel.s_a_m, kAccelLayer});
  return layers;
}

// One line s = s_m of the phase plane over e in [lo, hi] mm: straight on each piece where
// lambda is constant, a gap (NaN) where it switches.
Series line_at(const SmcParams& smc, double s_m, double lo_mm, double hi_mm, std::string label,
               const char* color, bool dashed) {
  std::vector<double> breaks = {lo_mm, hi_mm};
  if (smc.surface.kind == fw::control::SurfaceKind::two_lines) {
    const double e_k_mm = static_cast<double>(smc.surface.e_k_m) * 1e3;
    for (const double b : {-e_k_mm, e_k_mm})
      if (b > lo_mm && b < hi_mm) breaks.push_back(b);
  }
  std::sort(breaks.begin(), breaks.end());
  Series series{std::move(label), {}, {}, color, dashed, true};
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], b = breaks[k + 1];
    // The firmware's own rule for which lambda holds on this piece.
    const double lambda_s =
        fw::control::surface_lambda_s(smc.surface, static_cast<float>((a + b) / 2 * 1e-3));
    for (const double e_mm : {a, b}) {
      series.x.push_back(e_mm);
      series.y.push_back((s_m * 1e3 - e_mm) / lambda_s);
    }
    series.x.push_back(kNaN);
    series.y.push_back(kNaN);
  }
  return series;
}

// Vertical markers at e = +-e_k, where the two lines meet (inside [lo, hi] only).
std::optional<Series> e_k_markers(const SmcParams& smc, double lo_mm, double hi_mm,
                                  std::pair<double, double> rate_range) {
  if (smc.surface.kind != fw::control::SurfaceKind::two_lines) return std::nullopt;
  const double e_k_mm = static_cast<double>(smc.surface.e_k_m) * 1e3;
  Series s{"switch of lines e = +-e_k = " + mm_text(smc.surface.e_k_m), {}, {}, kGrey, true, true};
  for (const double e : {-e_k_mm, e_k_mm}) {
    if (e <= lo_mm || e >= hi_mm) continue;
    s.x.insert(s.x.end(), {e, e, kNaN});
    s.y.insert(s.y.end(), {rate_range.first, rate_range.second, kNaN});
  }
  if (s.x.empty()) return std::nullopt;
  return s;
}

std::pair<double, double> finite_range(const std::vector<double>& v) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const double x : v)
    if (std::isfinite(x)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  if (!(hi >= lo)) return {-1, 1};
  if (hi == lo) return {lo - 1, hi + 1};
  const double pad = 0.03 * (hi - lo);
  return {lo - pad, hi + pad};
}

double last_finite(const std::vector<double>& v) {
  for (auto it = v.rbegin(); it != v.rend(); ++it)
    if (std::isfinite(*it)) return *it;
  return 0;
}

void add_guides(Plot& plot, const std::optional<SmcParams>& smc, std::pair<double, double> e_range,
                std::pair<double, double> rate_range) {
  if (!smc) return;
  std::vector<Series> guides = sliding_guides(*smc, e_range.first, e_range.second);
  if (auto markers = e_k_markers(*smc, e_range.first, e_range.second, rate_range))
    guides.push_back(std::move(*markers));
  // Guides under the data: drawn first.
  plot.series.insert(plot.series.begin(), guides.begin(), guides.end());
}

std::string lines_label(const SmcParams& smc) {
  char buffer[160];
  if (smc.surface.kind == fw::control::SurfaceKind::one_line) {
    std::snprintf(buffer, sizeof buffer, "sliding line s = 0 (lambda = %g s)",
                  static_cast<double>(smc.surface.lambda_s));
  } else {
    std::snprintf(buffer, sizeof buffer, "sliding lines s = 0 (lambda2 = %g s, lambda1 = %g s)",
                  static_cast<double>(smc.surface.lambda2_far_s),
                  static_cast<double>(smc.surface.lambda1_near_s));
  }
  return buffer;
}

// s(t) as the unit computes it (the firmware's surface on the unit's e and e'), with the
// layers of its reaching law and acceleration correction.
Plot sliding_variable(const std::vector<double>& t, const std::vector<double>& e_m,
                      const std::vector<double>& e_dot_m_s, const SmcParams& smc) {
  std::vector<double> s_mm(t.size());
  for (std::size_t i = 0; i < t.size(); ++i)
    s_mm[i] = 1e3 * static_cast<double>(fw::control::surface(
                        smc.surface, static_cast<float>(e_m[i]), static_cast<float>(e_dot_m_s[i])));
  Plot p;
  p.id = "sliding_variable";
  p.title = "Sliding variable s(t)";
  p.x_label = "t [s]";
  p.y_label = "s [mm]";
  for (const auto& layer : layers_of(smc)) {
    Series edge{layer.label, {}, {}, layer.color, true, true};
    for (const double sign : {1.0, -1.0}) {
      edge.x.insert(edge.x.end(), {t.front(), t.back(), kNaN});
      edge.y.insert(edge.y.end(), {sign * layer.width_m * 1e3, sign * layer.width_m * 1e3, kNaN});
    }
    p.series.push_back(std::move(edge));
  }
  p.series.push_back({"s", t, std::move(s_mm), kBlue, false});
  return p;
}

// Near the target, centred on the final state: the unit's (e, e') beside the twin's true
// ones. e' is scaled to what the trajectories do there (the 95th percentile, so one fast
// pass through the window does not flatten the rest).
Plot phase_zoom(const std::vector<double>& e_mm, const std::vector<double>& e_dot_mm_s,
                const std::vector<double>& true_e_mm, const std::vector<double>& true_e_dot_mm_s,
                double window_mm, const std::optional<SmcParams>& smc) {
  const double final_e = last_finite(e_mm);
  const double final_true_e = last_finite(true_e_mm);
  // Centred between the two final states, wide enough for both.
  const double centre = (final_e + final_true_e) / 2;
  const auto range = zoom_range(centre, window_mm + std::abs(final_e - final_true_e) / 2);
  std::vector<double> near;
  auto collect = [&](const std::vector<double>& e, const std::vector<double>& rate) {
    for (std::size_t i = 0; i < e.size(); ++i)
      if (e[i] >= range.first && e[i] <= range.second && std::isfinite(rate[i]))
        near.push_back(std::abs(rate[i]));
  };
  collect(e_mm, e_dot_mm_s);
  collect(true_e_mm, true_e_dot_mm_s);
  const double half_width = (range.second - range.first) / 2;
  // A sliding mode law: tall enough for its line near the target to cross the whole window
  // (the design in view, the approach arriving from outside). Any other law: the window
  // crossed in 0.5 s at least, or what the trajectories do there.
  double rate = std::max(percentile(near, 95).value_or(0.0) * 1.2, half_width / 0.5);
  if (smc) {
    const double lambda_near_s = fw::control::surface_lambda_s(smc->surface, 0.0f);
    rate = 1.2 * (std::abs(centre) + half_width) / lambda_near_s;
  }
  Plot p;
  p.id = "phase_plane_near_target";
  p.title = "Phase plane near the target";
  p.x_label = "e [mm]";
  p.y_label = "e' [mm/s]";
  p.series.push_back({"unit's estimate (e, e')", e_mm, e_dot_mm_s, kBlue, false});
  p.series.push_back({"true (y_d - x, y_d' - x')", true_e_mm, true_e_dot_mm_s, kOrange, false});
  p.x_range = range;
  p.y_range = std::pair{-rate, rate};
  add_guides(p, smc, range, {-rate, rate});
  return p;
}

}  // namespace

std::string smc_design(const SmcParams& smc) {
  using fw::control::ReachingKind;
  auto num = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    return std::string(buffer);
  };
  const auto& f = smc.surface;
  const auto& r = smc.reaching;
  std::string out = f.kind == fw::control::SurfaceKind::one_line
                        ? "one line s = e + lambda e', lambda = " + num(f.lambda_s) + " s"
                        : "two lines: s = e + lambda2 e' for |e| > e_k = " + mm_text(f.e_k_m) +
                              ", lambda2 = " + num(f.lambda2_far_s) +
                              " s; s = e + lambda1 e' nearer, lambda1 = " + num(f.lambda1_near_s) +
                              " s";
  out += "; u_max = " + num(r.u_max);
  switch (r.kind) {
    case ReachingKind::switching:
      out += ", switching law u = u_max sign(s)";
      break;
    case ReachingKind::boundary_layer:
      out += ", boundary layer s_k = " + mm_text(r.s_k_m);
      break;
    case ReachingKind::modified_boundary_layer:
      out += ", modified boundary layer s_k = " + mm_text(r.s_k_m) + ", u0 = " + num(r.u0);
      break;
    case ReachingKind::double_modified_boundary_layer:
      out += ", double modified boundary layer s_k1 = " + mm_text(r.s_k1_m) +
             ", s_k2 = " + mm_text(r.s_k2_m) + ", u0 = " + num(r.u0) + ", delta = " + num(r.delta);
      break;
  }
  out += smc.accel.enabled ? "; acceleration correction s_a = " + mm_text(smc.accel.s_a_m)
                           : "; no acceleration correction";
  out += smc.pulse.enabled ? "; pulse number modification on" : "; no pulse number modification";
  return out;
}

std::pair<double, double> zoom_range(double final_value, double half_min) {
  const double half = std::max(half_min, 1.1 * std::abs(final_value));
  return {final_value - half, final_value + half};
}

std::vector<Series> sliding_guides(const SmcParams& smc, double e_lo_mm, double e_hi_mm) {
  std::vector<Series> guides;
  for (const auto& layer : layers_of(smc)) {
    Series upper = line_at(smc, layer.width_m, e_lo_mm, e_hi_mm, layer.label, layer.color, true);
    const Series lower = line_at(smc, -layer.width_m, e_lo_mm, e_hi_mm, "", layer.color, true);
    upper.x.insert(upper.x.end(), lower.x.begin(), lower.x.end());
    upper.y.insert(upper.y.end(), lower.y.begin(), lower.y.end());
    guides.push_back(std::move(upper));
  }
  guides.push_back(line_at(smc, 0.0, e_lo_mm, e_hi_mm, lines_label(smc), kLine, false));
  return guides;
}

std::vector<Plot> experiment_plots(const Trace& trace, double resolution_m,
                                   const std::optional<SmcParams>& smc, double zoom_counts) {
  std::vector<Plot> plots;
  const auto t = trace.column("t_s");
  if (!has_column(trace, "y_d_m")) {
    Plot x;
    x.id = "position";
    x.title = "Position (open loop)";
    x.x_label = "t [s]";
    x.y_label = "x [mm]";
    x.series.push_back({"x", t, scaled(trace.column("x_m"), 1e3), kBlue, false});
    plots.push_back(std::move(x));
    Plot v;
    v.id = "valve_command";
    v.title = "Valve command";
    v.x_label = "t [s]";
    v.y_label = "u [V]";
    v.series.push_back({"valve", t, trace.column("valve_cmd_v"), kOrange, false});
    plots.push_back(std::move(v));
    plots.push_back(pressures(t, trace));
    return plots;
  }

  const auto x_mm = scaled(trace.column("x_m"), 1e3);
  const auto y_d_mm = scaled(trace.column("y_d_m"), 1e3);
  Plot response;
  response.id = "time_response";
  response.title = "Time response";
  response.x_label = "t [s]";
  response.y_label = "position [mm]";
  response.series.push_back({"x", t, x_mm, kBlue, false});
  response.series.push_back({"y_d", t, y_d_mm, kOrange, true});
  plots.push_back(std::move(response));

  // What the law asked for beside what reached the valve (after the unit's limit and state
  // machine): where they differ the unit, not the law, decided.
  Plot command;
  command.id = "valve_command";
  command.title = "Valve command";
  command.x_label = "t [s]";
  command.y_label = "u [-1, 1]";
  if (has_column(trace, "u_law"))
    command.series.push_back({"u_law (the law)", t, trace.column("u_law"), kGrey, true});
  command.series.push_back({"u (to the valve)", t, trace.column("u"), kGreen, false});
  command.y_range = std::pair{-1.05, 1.05};
  plots.push_back(std::move(command));

  // The unit's own e and e' (what its sliding surface is computed from).
  const auto e_m = trace.column("e_m");
  const auto e_dot_m_s = trace.column("e_dot_m_s");
  if (smc) plots.push_back(sliding_variable(t, e_m, e_dot_m_s, *smc));
  const auto e_mm = scaled(e_m, 1e3);
  const auto e_dot_mm_s = scaled(e_dot_m_s, 1e3);
  Plot phase;
  phase.id = "phase_plane";
  phase.title = "Phase plane";
  phase.x_label = "e [mm]";
  phase.y_label = "e' [mm/s]";
  phase.series.push_back({"(e, e') as the unit estimates them", e_mm, e_dot_mm_s, kBlue, false});
  {
    const auto e_range = finite_range(e_mm);
    const auto rate_range = finite_range(e_dot_mm_s);
    phase.x_range = e_range;
    phase.y_range = rate_range;
    add_guides(phase, smc, e_range, rate_range);
  }
  plots.push_back(std::move(phase));

  // The twin's true error and its rate, to show what the estimator makes of them.
  std::vector<double> true_e_mm(t.size()), true_e_dot_mm_s(t.size());
  const auto v_m_s =
      has_column(trace, "v_m_s") ? trace.column("v_m_s") : std::vector<double>(t.size(), kNaN);
  const auto y_d_dot_m_s = has_column(trace, "y_d_dot_m_s") ? trace.column("y_d_dot_m_s")
                                                            : std::vector<double>(t.size(), 0.0);
  for (std::size_t i = 0; i < t.size(); ++i) {
    true_e_mm[i] = y_d_mm[i] - x_mm[i];
    true_e_dot_mm_s[i] = (y_d_dot_m_s[i] - v_m_s[i]) * 1e3;
  }
  const double window_mm = zoom_counts * resolution_m * 1e3;
  plots.push_back(phase_zoom(e_mm, e_dot_mm_s, true_e_mm, true_e_dot_mm_s, window_mm, smc));

  // The last counts of the approach, invisible on the scale of the move: centred on where
  // the error ends, the unit's measured error (in counts) beside the true one.
  Plot near;
  near.id = "error_near_target";
  near.title = "Error near the target";
  near.x_label = "t [s]";
  near.y_label = "error [mm]";
  const double final_true = last_finite(true_e_mm);
  const double final_measured = last_finite(e_mm);
  near.x_range = std::pair{t.front(), t.back()};
  near.y_range = zoom_range((final_true + final_measured) / 2,
                            window_mm + std::abs(final_true - final_measured) / 2);
  near.series.push_back({"e (the unit, counts)", t, e_mm, kBlue, false});
  near.series.push_back({"y_d - x (true)", t, true_e_mm, kOrange, false});
  plots.push_back(std::move(near));
  plots.push_back(pressures(t, trace));
  return plots;
}

}  // namespace servopneu::sim::report
