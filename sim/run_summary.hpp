#pragma once
// summary.json: what was run (every effective key) and the figures of the plant's motion
// that every run has; closed-loop runs add their control metrics on top.
#include <nlohmann/json.hpp>

#include "plant/axis_model.hpp"
#include "sim/scenario.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

// Normal litres: air at the ISO 8778 standard reference atmosphere (20 degC, 1 bar,
// 65 % RH), density 1.185 kg/m^3, the reference of pneumatic consumption figures.
inline constexpr double kNormalAirDensityKgPerM3 = 1.185;

nlohmann::json summarize_run(const Scenario& scenario, const char* kind, const TraceSink& trace,
                             const plant::AxisModel& axis, double wall_s);

}  // namespace servopneu::sim
