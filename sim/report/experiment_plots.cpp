#include "sim/report/experiment_plots.hpp"

#include <algorithm>
#include <cmath>

#include "sim/sweep.hpp"

namespace servopneu::sim::report {

namespace {

constexpr const char* kBlue = "#1f5fa8";
constexpr const char* kOrange = "#d9731a";
constexpr const char* kGreen = "#2a8a3a";
constexpr const char* kRed = "#b8312f";

bool has_column(const Trace& trace, const char* name) {
  const auto& columns = trace.columns();
  return std::find(columns.begin(), columns.end(), name) != columns.end();
}

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

Plot pressures(const std::vector<double>& t, const Trace& trace) {
  Plot p;
  p.title = "Chamber pressures";
  p.x_label = "t [s]";
  p.y_label = "p [bar abs]";
  p.series.push_back({"p_A", t, scaled(trace.column("pa_pa"), 1e-5), kRed, false});
  p.series.push_back({"p_B", t, scaled(trace.column("pb_pa"), 1e-5), kGreen, false});
  return p;
}

// Near the target: e within the window; e' scaled to what the trajectory does there
// (its 95th percentile, so one fast pass through the origin does not flatten the rest).
Plot phase_zoom(const std::vector<double>& e_mm, const std::vector<double>& e_dot_mm_s,
                double window_mm) {
  std::vector<double> near;
  for (std::size_t i = 0; i < e_mm.size(); ++i)
    if (std::abs(e_mm[i]) <= window_mm && std::isfinite(e_dot_mm_s[i]))
      near.push_back(std::abs(e_dot_mm_s[i]));
  const double rate_floor = window_mm / 0.5;  // the window crossed in 0.5 s
  const double rate = std::max(percentile(near, 95).value_or(0.0) * 1.2, rate_floor);
  Plot p;
  p.title = "Phase plane near the target";
  p.x_label = "e [mm]";
  p.y_label = "e' [mm/s]";
  p.series.push_back({"(e, e')", e_mm, e_dot_mm_s, kBlue, false});
  p.x_range = std::pair{-window_mm, window_mm};
  p.y_range = std::pair{-rate, rate};
  return p;
}

}  // namespace

std::vector<Plot> experiment_plots(const Trace& trace, double resolution_m, double zoom_counts) {
  std::vector<Plot> plots;
  const auto t = trace.column("t_s");
  if (!has_column(trace, "y_d_m")) {
    Plot x;
    x.title = "Position (open loop)";
    x.x_label = "t [s]";
    x.y_label = "x [mm]";
    x.series.push_back({"x", t, scaled(trace.column("x_m"), 1e3), kBlue, false});
    plots.push_back(std::move(x));
    Plot v;
    v.title = "Valve command";
    v.x_label = "t [s]";
    v.y_label = "u [V]";
    v.series.push_back({"valve", t, trace.column("valve_cmd_v"), kOrange, false});
    plots.push_back(std::move(v));
    plots.push_back(pressures(t, trace));
    return plots;
  }

  Plot response;
  response.title = "Time response";
  response.x_label = "t [s]";
  response.y_label = "position [mm]";
  response.series.push_back({"x", t, scaled(trace.column("x_m"), 1e3), kBlue, false});
  response.series.push_back({"y_d", t, scaled(trace.column("y_d_m"), 1e3), kOrange, true});
  plots.push_back(std::move(response));

  Plot command;
  command.title = "Valve command";
  command.x_label = "t [s]";
  command.y_label = "u [-1, 1]";
  command.series.push_back({"u", t, trace.column("u"), kGreen, false});
  command.y_range = std::pair{-1.05, 1.05};
  plots.push_back(std::move(command));

  // The unit's own e and e' (what its sliding surface is computed from).
  const auto e_mm = scaled(trace.column("e_m"), 1e3);
  const auto e_dot_mm_s = scaled(trace.column("e_dot_m_s"), 1e3);
  Plot phase;
  phase.title = "Phase plane";
  phase.x_label = "e [mm]";
  phase.y_label = "e' [mm/s]";
  phase.series.push_back({"(e, e')", e_mm, e_dot_mm_s, kBlue, false});
  plots.push_back(std::move(phase));
  const double window_mm = zoom_counts * resolution_m * 1e3;
  plots.push_back(phase_zoom(e_mm, e_dot_mm_s, window_mm));

  // The last counts of the approach, invisible on the scale of the move: the true error.
  std::vector<double> error_mm = scaled(trace.column("y_d_m"), 1e3);
  const auto x_mm = scaled(trace.column("x_m"), 1e3);
  for (std::size_t i = 0; i < error_mm.size(); ++i) error_mm[i] -= x_mm[i];
  Plot near;
  near.title = "Error near the target";
  near.x_label = "t [s]";
  near.y_label = "y_d - x [mm]";
  near.series.push_back({"y_d - x", t, std::move(error_mm), kBlue, false});
  near.x_range = std::pair{t.front(), t.back()};
  near.y_range = std::pair{-window_mm, window_mm};
  plots.push_back(std::move(near));
  plots.push_back(pressures(t, trace));
  return plots;
}

}  // namespace servopneu::sim::report
