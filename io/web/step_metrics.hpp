#pragma once
// The figures of a step test from the unit's own samples (the server's history), with the
// project's metric definitions (sim/metrics.hpp, docs/metrics.md) applied to the measured
// position: the page sees what the unit sees, never the twin's true position.
#include <optional>
#include <vector>

#include "firmware/unit/axis_io.hpp"
#include "io/web/sample_history.hpp"
#include "sim/metrics.hpp"

namespace servopneu::io::web {

struct StepMetrics {
  double from_m = 0;        // the demand before the step
  double target_m = 0;      // the set-point at the end of the recording
  double resolution_m = 0;  // one sensor count
  double band_m = 0;        // the settling band, max(0.01 mm, one count)
  std::size_t samples = 0;
  sim::PositioningMetrics metrics;  // x = the measured position
};

// `samples` from the step command on (its `seq`); nullopt when they hold no move of at
// least one count.
std::optional<StepMetrics> measure_step(const std::vector<Sample>& samples,
                                        fw::PositionSensorKind sensor);

}  // namespace servopneu::io::web
