#pragma once
// The figures of a closed-loop positioning run (definitions: docs/metrics.md).
#include <nlohmann/json.hpp>

#include "sim/trace.hpp"

namespace servopneu::sim {

struct MoveWindow {
  double start_s = 0;           // the demand starts to change (step time)
  double from_m = 0;            // demanded position before the move
  double target_m = 0;          // demanded position after it
  double band_m = 10e-6;        // settling band, max(0.01 mm, one sensor count)
  double resolution_m = 10e-6;  // one sensor count
};

struct PositioningMetrics {
  double final_error_mm = 0;      // target - true position at the end of the run
  double final_error_counts = 0;  // target - measured position, in sensor counts
  double overshoot_mm = 0;        // furthest excursion past the target, >= 0
  double rise_time_s = 0;         // 10 % -> 90 % of the move; NaN if never reached
  double settling_time_s = 0;     // from start until |target - x| stays within the band
  bool settled = false;
  // When the demand stopped moving: the first sample from which the demand's speed (column
  // y_d_dot_m_s) and, where the trace has it, acceleration (y_d_ddot_m_s2) stay 0, after
  // the start; the start itself for a step demand or a trace without those columns.
  double profile_end_s = 0;
  // From profile_end_s until |target - x| stays within the band (0 if it already was);
  // NaN if never settled. What a PLC waits for after its profile, whatever the move's size.
  double settled_after_profile_s = 0;
  // The hold phase: from hold_start_s (the first sample in it) to the end of the run.
  double hold_start_s = 0;
  double hold_peak_to_peak_mm = 0;      // true position over the hold phase (limit cycles)
  double valve_reversals_per_s = 0;     // sign changes of u in the hold phase (chattering)
  double min_exhaust_pressure_bar = 0;  // exhausting chamber, during the move
  double air_consumption_nl = 0;        // whole run
  double max_abs_u = 0;                 // whole run, normalized valve command

  nlohmann::json to_json() const;
};

// Columns used: t_s (increasing), x_m, x_meas_m, u, pa_pa, pb_pa, and if present
// y_d_dot_m_s (and y_d_ddot_m_s2), the demand's profile. The hold phase is the
// last hold_fraction of the time after the start (at least two samples). Two passes over
// the rows, keeping a few running figures: a trace on disk is measured in bounded memory.
PositioningMetrics measure_positioning(const TraceSink& trace, const MoveWindow& move,
                                       double air_consumption_nl, double hold_fraction = 0.3);

}  // namespace servopneu::sim
