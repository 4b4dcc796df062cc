#pragma once
// The plots of one run, the two kinds the thesis draws for every experiment (time response
// and phase plane) plus the valve command, the sliding variable and the chamber pressures.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/control/sliding_mode.hpp"
#include "sim/report/svg_plot.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim::report {

using SmcParams = fw::control::SlidingModeParams<float>;

// The range a zoom view shows around the final value `final_value` (the error at the end of
// the run): centred on it, at least +-half_min wide, and wide enough that 0 (the target)
// stays in view.
std::pair<double, double> zoom_range(double final_value, double half_min);

// Closed loop (the trace has y_d_m): x and y_d over t; u_law and u over t; for a sliding mode
// law (smc given) s over t with its layers; the phase plane (e, e') with the sliding line(s)
// and the boundary layers drawn in; the phase plane near the target, centred on the final
// state, with the unit's estimate beside the twin's true e and e'; the error over t in the
// same window; pa and pb over t.
// Open loop: x over t, valve volts over t, pa and pb over t.
std::vector<Plot> experiment_plots(const Trace& trace, double resolution_m,
                                   const std::optional<SmcParams>& smc = std::nullopt,
                                   double zoom_counts = 25);

// The sliding line s = 0 and the edges s = +-width_m of each layer of the law, as phase-plane
// guide series over e in [e_lo_mm, e_hi_mm] (e in mm, e' in mm/s): each piece of the line is
// e' = (s - e) / lambda(e), with lambda switching at +-e_k for two lines.
// The design in one line, as a control engineer states it: the lines, the layers, the
// corrections ("two lines: lambda2 = 0.05 s for |e| > e_k = 0.5 mm, lambda1 = 0.16 s; ...").
std::string smc_design(const SmcParams& smc);

std::vector<Series> sliding_guides(const SmcParams& smc, double e_lo_mm, double e_hi_mm);

}  // namespace servopneu::sim::report
