#pragma once
// An open-loop run: the valve follows [input] valve_volts, the twin integrates each
// period with the command held, the position sensor reports what the firmware would see.
#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

struct RunResult {
  Trace trace;
  nlohmann::json summary;
};

RunResult run_open_loop(const Scenario& scenario);
// The same run with its rows going to `trace` (columns: open_loop_columns()), which the
// summary reads back; returns the summary.
nlohmann::json run_open_loop(const Scenario& scenario, TraceSink& trace);
const std::vector<std::string>& open_loop_columns();

}  // namespace servopneu::sim
