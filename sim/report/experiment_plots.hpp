#pragma once
// The plots of one run, the two kinds the thesis draws for every experiment (time response
// and phase plane) plus the valve command and the chamber pressures.
#include <vector>

#include "sim/report/svg_plot.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim::report {

// Closed loop (the trace has y_d_m): x and y_d over t, u over t, the phase plane (e, e')
// whole and zoomed to +-zoom_counts sensor counts around the target, the true error over t
// in that window, pa and pb over t.
// Open loop: x over t, valve volts over t, pa and pb over t.
std::vector<Plot> experiment_plots(const Trace& trace, double resolution_m,
                                   double zoom_counts = 25);

}  // namespace servopneu::sim::report
