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
          {"profile_end_s", profile_end_s},
          {"settled_after_profile_s", number_or_null(settled_after_profile_s)},
          {"hold_start_s", hold_start_s},
          {"hold_peak_to_peak_mm", hold_peak_to_peak_mm},
          {"valve_reversals_per_s", valve_reversals_per_s},
          {"min_exhaust_pressure_bar", number_or_null(min_exhaust_pressure_bar)},
          {"air_consumption_nl", air_consumption_nl},
          {"max_abs_u", max_abs_u}};
}

PositioningMetrics measure_positioning(const TraceSink& trace, const MoveWindow& move,
                                       double air_consumption_nl, double hold_fraction) {
  const std::size_t c_t = trace.column_index("t_s");
  const std::size_t c_x = trace.column_index("x_m");
  const std::size_t c_x_meas = trace.column_index("x_meas_m");
  const std::size_t c_u = trace.column_index("u");
  const std::size_t c_pa = trace.column_index("pa_pa");
  const std::size_t c_pb = trace.column_index("pb_pa");
  const std::size_t n = trace.rows();
  const auto& columns = trace.columns();
  const auto has_column = [&columns](const char* name) {
    return std::find(columns.begin(), columns.end(), name) != columns.end();
  };
  // The demand's speed is enough (it is 0 only at the profile's ends); its acceleration,
  // where the trace has it, also catches a profile that pauses at speed 0.
  const bool has_profile = has_column("y_d_dot_m_s");
  const bool has_accel = has_column("y_d_ddot_m_s2");
  const std::size_t c_v_d = has_profile ? trace.column_index("y_d_dot_m_s") : 0;
  const std::size_t c_a_d = has_accel ? trace.column_index("y_d_ddot_m_s2") : 0;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  PositioningMetrics m;
  m.air_consumption_nl = air_consumption_nl;
  if (n == 0) return m;
  const double direction = move.target_m >= move.from_m ? 1.0 : -1.0;
  const double distance = std::abs(move.target_m - move.from_m);
  const std::size_t c_exhaust = direction > 0 ? c_pb : c_pa;

  // Pass 1: the move. `first` is the first sample at or after the start; the move ends
  // at the sample after the last one outside the band (or at the end, unsettled), so
  // the figures at that sample are kept whenever a sample leaves the band.
  std::size_t first = n;
  double t_first = 0, t_last = 0, x_last = 0, x_meas_last = 0;
  double t10 = nan, t90 = nan;
  double furthest_past = 0;
  std::size_t last_outside = 0;
  bool ever_outside = false;
  bool after_outside = false;  // the previous sample was outside the band
  double t_after_last_outside = nan;
  // The demand moved at the previous sample; profile_end is the first sample after that.
  bool demand_was_moving = false;
  double profile_end = nan;
  double min_exhaust = std::numeric_limits<double>::infinity();
  double min_exhaust_at_settling = min_exhaust;
  std::size_t i = 0;
  trace.for_each_row([&](const double* row) {
    const double t = row[c_t], x = row[c_x];
    t_last = t;
    x_last = x;
    x_meas_last = row[c_x_meas];
    m.max_abs_u = std::max(m.max_abs_u, std::abs(row[c_u]));
    if (first == n && !(t < move.start_s)) {
      first = i;
      t_first = t;
    }
    if (first <= i) {
      if (std::isnan(profile_end) || demand_was_moving) profile_end = t;
      demand_was_moving = has_profile && (row[c_v_d] != 0 || (has_accel && row[c_a_d] != 0));
      const double progress = direction * (x - move.from_m);
      if (distance > 0 && std::isnan(t10) && progress >= 0.1 * distance) t10 = t;
      if (distance > 0 && std::isnan(t90) && progress >= 0.9 * distance) t90 = t;
      furthest_past = std::max(furthest_past, direction * (x - move.target_m));
      min_exhaust = std::min(min_exhaust, row[c_exhaust]);
      if (after_outside) {
        t_after_last_outside = t;
        min_exhaust_at_settling = min_exhaust;
      }
      after_outside = std::abs(move.target_m - x) > move.band_m;
      if (after_outside) {
        last_outside = i;
        ever_outside = true;
      }
    }
    ++i;
  });

  m.final_error_mm = (move.target_m - x_last) * 1e3;
  m.final_error_counts = std::round((move.target_m - x_meas_last) / move.resolution_m);
  m.overshoot_mm = furthest_past * 1e3;
  m.rise_time_s = distance > 0 ? t90 - t10 : 0.0;
  m.settled = !ever_outside || last_outside + 1 < n;
  m.settling_time_s = !ever_outside ? 0.0 : (m.settled ? t_after_last_outside - move.start_s : nan);
  // A demand still moving at the last sample has no end within the run: the run's end.
  m.profile_end_s = demand_was_moving ? t_last : (std::isnan(profile_end) ? t_last : profile_end);
  const double settled_at_s = !ever_outside ? t_first : t_after_last_outside;
  m.settled_after_profile_s = m.settled ? std::max(0.0, settled_at_s - m.profile_end_s) : nan;

  // During the move (until settled, or the end): the exhausting chamber is B when moving
  // towards +x (A fills), A when moving towards -x.
  const double exhaust = m.settled && ever_outside ? min_exhaust_at_settling : min_exhaust;
  m.min_exhaust_pressure_bar = std::isfinite(exhaust) ? exhaust / 1e5 : nan;

  // Pass 2: the hold phase, from hold_first to the end. With t increasing, a sample is
  // in it when it is at or after the start and at or after hold_start_s, and the last
  // two samples always are.
  const double after_start_s = t_last - (first < n ? t_first : t_last);
  const double hold_start_s = t_last - hold_fraction * after_start_s;
  const std::size_t last_two = n >= 2 ? n - 2 : 0;
  const bool hold_searched = n - 1 > first;
  bool in_hold = false;
  double t_hold_first = 0, lo = 0, hi = 0;
  int reversals = 0;
  int last_side = 0;
  i = 0;
  trace.for_each_row([&](const double* row) {
    if (!in_hold) {
      in_hold = i >= last_two ||
                (hold_searched && i >= first && (i >= n - 1 || row[c_t] >= hold_start_s));
      if (in_hold) {
        t_hold_first = row[c_t];
        lo = hi = row[c_x];
      }
    }
    if (in_hold) {
      lo = std::min(lo, row[c_x]);
      hi = std::max(hi, row[c_x]);
      const double u = row[c_u];
      const int side = u > kReversalDeadBand ? 1 : (u < -kReversalDeadBand ? -1 : 0);
      if (side != 0) {
        if (last_side != 0 && side != last_side) ++reversals;
        last_side = side;
      }
    }
    ++i;
  });
  m.hold_start_s = t_hold_first;
  m.hold_peak_to_peak_mm = (hi - lo) * 1e3;
  const double hold_s = t_last - t_hold_first;
  m.valve_reversals_per_s = hold_s > 0 ? reversals / hold_s : 0.0;
  return m;
}

}  // namespace servopneu::sim
