#include "sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace servopneu::sim {

namespace {

// JSON has no NaN: a figure that does not exist (never rose, never settled) is null.
nlohmann::json number_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

// A valve command this close to the closed centre counts as neither side: the centre
// dead band of the spool (overlap, 1-2 % of travel) makes such commands do nothing.
constexpr double kReversalDeadBand = 0.005;

}  // namespace

nlohmann::json PositioningMetrics::to_json() const {
  return {{"final_error_mm", final_error_mm},
          {"final_error_counts", final_error_counts},
          {"overshoot_mm", overshoot_mm},
          {"rise_time_s", number_or_null(rise_time_s)},
          {"settling_time_s", number_or_null(settling_time_s)},
          {"settled", settled},
          {"hold_peak_to_peak_mm", hold_peak_to_peak_mm},
          {"valve_reversals_per_s", valve_reversals_per_s},
          {"min_exhaust_pressure_bar", number_or_null(min_exhaust_pressure_bar)},
          {"air_consumption_nl", air_consumption_nl},
          {"max_abs_u", max_abs_u}};
}

PositioningMetrics measure_positioning(const Trace& trace, const MoveWindow& move,
                                       double air_consumption_nl, double hold_fraction) {
  const auto t = trace.column("t_s");
  const auto x = trace.column("x_m");
  const auto x_meas = trace.column("x_meas_m");
  const auto u = trace.column("u");
  const auto pa = trace.column("pa_pa");
  const auto pb = trace.column("pb_pa");
  const std::size_t n = t.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();

  PositioningMetrics m;
  m.air_consumption_nl = air_consumption_nl;
  if (n == 0) return m;
  const double direction = move.target_m >= move.from_m ? 1.0 : -1.0;
  const double distance = std::abs(move.target_m - move.from_m);

  m.final_error_mm = (move.target_m - x.back()) * 1e3;
  m.final_error_counts = std::round((move.target_m - x_meas.back()) / move.resolution_m);

  std::size_t first = 0;
  while (first < n && t[first] < move.start_s) ++first;

  double t10 = nan, t90 = nan;
  double furthest_past = 0;
  std::size_t last_outside = first;
  bool ever_outside = false;
  for (std::size_t i = first; i < n; ++i) {
    const double progress = direction * (x[i] - move.from_m);
    if (distance > 0 && std::isnan(t10) && progress >= 0.1 * distance) t10 = t[i];
    if (distance > 0 && std::isnan(t90) && progress >= 0.9 * distance) t90 = t[i];
    furthest_past = std::max(furthest_past, direction * (x[i] - move.target_m));
    if (std::abs(move.target_m - x[i]) > move.band_m) {
      last_outside = i;
      ever_outside = true;
    }
  }
  m.overshoot_mm = furthest_past * 1e3;
  m.rise_time_s = distance > 0 ? t90 - t10 : 0.0;
  m.settled = !ever_outside || last_outside + 1 < n;
  m.settling_time_s = !ever_outside ? 0.0 : (m.settled ? t[last_outside + 1] - move.start_s : nan);

  // During the move (until settled, or the end): the exhausting chamber is B when moving
  // towards +x (A fills), A when moving towards -x.
  const std::size_t move_end = m.settled && ever_outside ? last_outside + 1 : n - 1;
  double min_exhaust = std::numeric_limits<double>::infinity();
  for (std::size_t i = first; i <= move_end && i < n; ++i)
    min_exhaust = std::min(min_exhaust, direction > 0 ? pb[i] : pa[i]);
  m.min_exhaust_pressure_bar = std::isfinite(min_exhaust) ? min_exhaust / 1e5 : nan;

  const double after_start_s = t.back() - (first < n ? t[first] : t.back());
  const double hold_start_s = t.back() - hold_fraction * after_start_s;
  std::size_t hold_first = n - 1;
  while (hold_first > first && t[hold_first - 1] >= hold_start_s) --hold_first;
  hold_first = std::min(hold_first, n >= 2 ? n - 2 : 0);
  double lo = x[hold_first], hi = x[hold_first];
  int reversals = 0;
  int last_side = 0;
  for (std::size_t i = hold_first; i < n; ++i) {
    lo = std::min(lo, x[i]);
    hi = std::max(hi, x[i]);
    const int side = u[i] > kReversalDeadBand ? 1 : (u[i] < -kReversalDeadBand ? -1 : 0);
    if (side != 0) {
      if (last_side != 0 && side != last_side) ++reversals;
      last_side = side;
    }
  }
  m.hold_peak_to_peak_mm = (hi - lo) * 1e3;
  const double hold_s = t.back() - t[hold_first];
  m.valve_reversals_per_s = hold_s > 0 ? reversals / hold_s : 0.0;

  for (double ui : u) m.max_abs_u = std::max(m.max_abs_u, std::abs(ui));
  return m;
}

}  // namespace servopneu::sim
