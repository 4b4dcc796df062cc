#pragma once
// The firmware positioning unit and the twin in lockstep: every period the unit ticks on
// what the sensors deliver, its valve command is held while the twin integrates the
// period. A virtual PLC enables the unit (CiA 402) and issues the scenario's set-points.
// Deterministic: the same scenario and seed give the same trace, bit for bit.
#include "sim/open_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {

RunResult run_closed_loop(const Scenario& scenario);
// The same run with its rows going to `trace` (columns: closed_loop_columns()), which
// the summary and metrics read back; returns the summary.
nlohmann::json run_closed_loop(const Scenario& scenario, TraceSink& trace);
const std::vector<std::string>& closed_loop_columns();
// Only the run's positioning metrics (summary["metrics"] of run_closed_loop, equal bit for
// bit), without the trace's other columns and the summary: what a sweep point needs.
nlohmann::json closed_loop_metrics(const Scenario& scenario);

// Open or closed loop, as the scenario says.
RunResult run_scenario(const Scenario& scenario);
nlohmann::json run_scenario(const Scenario& scenario, TraceSink& trace);
const std::vector<std::string>& trace_columns(const Scenario& scenario);

}  // namespace servopneu::sim
