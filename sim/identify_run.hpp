#pragma once
// `servopneu identify`: the firmware's commissioning routine (firmware/commissioning/) run
// on the twin through TwinHal exactly as the unit would run it (the routine sees only what
// the HAL gives), and its figures set beside the twin's true values.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/commissioning/commissioning.hpp"
#include "sim/scenario.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

using IdentifyReal = double;
using Commissioning = fw::commissioning::Commissioning<IdentifyReal>;
using CommissioningResult = fw::commissioning::CommissioningResult<IdentifyReal>;

// The routine's settings from the scenario: the soft limits of the unit's configuration,
// the nominal model from the data sheet (the preset's geometry and valve size, the stated
// supply); mass, overlap and friction stay the firmware's defaults: they are measured.
fw::commissioning::CommissioningConfig<IdentifyReal> commissioning_config(const Scenario& scenario);

const std::vector<std::string>& identify_columns();

struct IdentifyOutcome {
  CommissioningResult result;
  nlohmann::json identified;  // identified.json: each figure, the truth, the relative error
};

// Runs the routine to its end (or run.duration_s, at most 120 s of twin time), rows to
// `trace` (identify_columns()).
IdentifyOutcome run_identify(const Scenario& scenario, TraceSink& trace);

// The twin's true values of what the routine identifies (host side only).
nlohmann::json true_axis_values(const Scenario& scenario,
                                const std::vector<double>& frequency_positions_m);

}  // namespace servopneu::sim
