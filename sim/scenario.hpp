#pragma once
// A scenario: everything one run needs, read from a TOML file with --set overrides.
// The keys, their units and ranges live in one table (sim/scenario_keys.cpp), which also
// prints the reference (`servopneu keys`) and docs/scenarios.md.
#include <string>
#include <utility>
#include <vector>

#include "plant/axis_params.hpp"

namespace servopneu::sim {

// Open-loop drive of the proportional valve: piecewise constant volts from each t_s on.
struct OpenLoopInput {
  std::vector<std::pair<double, double>> valve_volts{{0.0, 5.0}};  // [t_s, volts]
  double start_position_m = 0.1;  // piston at rest here at t = 0 (mid-stroke of dsnu25)
};

struct RunParams {
  double duration_s = 1.0;
  double period_s = 0.002;  // control / logging period (the thesis's 2 ms)
  unsigned seed = 1;
};

struct Scenario {
  std::string source;  // the file it came from, for messages and the summary
  plant::AxisParams axis;
  OpenLoopInput input;
  RunParams run;
};

// Reads `path`, applies the overrides ("section.key=value", TOML value syntax; bare words
// are strings), checks every key, type, range and cross-field rule. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Volts commanded at time t (piecewise constant; before the first point: closed centre).
double valve_volts_at(const OpenLoopInput& input, double t_s);

}  // namespace servopneu::sim
