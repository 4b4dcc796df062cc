#include "io/web/step_metrics.hpp"

#include <algorithm>
#include <cmath>

#include "sim/trace.hpp"

namespace servopneu::io::web {

std::optional<StepMetrics> measure_step(const std::vector<Sample>& samples,
                                        fw::PositionSensorKind sensor) {
  if (samples.size() < 2) return std::nullopt;
  StepMetrics out;
  out.resolution_m = static_cast<double>(fw::unit::resolution_nm_x32(sensor)) / 32.0 * 1e-9;
  // The band docs/metrics.md defines: max(0.01 mm, one sensor count).
  out.band_m = std::max(10e-6, out.resolution_m);
  out.from_m = samples.front().snapshot.y_d_m;
  out.target_m = samples.back().snapshot.target_nm * 1e-9;
  out.samples = samples.size();
  if (std::abs(out.target_m - out.from_m) < out.resolution_m) return std::nullopt;
  // The metric columns, with the measured position standing for x: the unit has no other.
  // Without pressure sensors the pressures are absent (NaN, so no minimum is reported).
  sim::Trace trace({"t_s", "x_m", "x_meas_m", "u", "pa_pa", "pb_pa"});
  trace.reserve_rows(samples.size());
  const double nan = std::nan("");
  for (const Sample& sample : samples) {
    const auto& s = sample.snapshot;
    trace.add_row({s.time_us * 1e-6, s.x_meas_m, s.x_meas_m, s.u,
                   s.has_pressures ? double(s.pa_meas_pa) : nan,
                   s.has_pressures ? double(s.pb_meas_pa) : nan});
  }
  sim::MoveWindow move;
  move.start_s = samples.front().snapshot.time_us * 1e-6;
  move.from_m = out.from_m;
  move.target_m = out.target_m;
  move.band_m = out.band_m;
  move.resolution_m = out.resolution_m;
  out.metrics = sim::measure_positioning(trace, move, 0.0);
  return out;
}

}  // namespace servopneu::io::web
