#pragma once
// The firmware positioning unit and the twin in lockstep: every period the unit ticks on
// what the sensors deliver, its valve command is held while the twin integrates the
// period. A virtual PLC enables the unit (CiA 402) and issues the scenario's set-points.
// Deterministic: the same scenario and seed give the same trace, bit for bit.
#include "sim/open_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {

RunResult run_closed_loop(const Scenario& scenario);

// Open or closed loop, as the scenario says.
RunResult run_scenario(const Scenario& scenario);

}  // namespace servopneu::sim
