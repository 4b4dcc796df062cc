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

// How often the routine runs on the same twin: a second run starts from where the first
// stopped, after `pause_s` with the safe command, on the model the first one identified
// (as the unit does when an operator presses start again).
// abort_after_s > 0 aborts every run but the last after that much of its time (halt,
// quick stop): the next starts from wherever the piston came to rest.
struct IdentifyRepeat {
  int runs = 1;
  double pause_s = 1.0;
  double abort_after_s = 0.0;
};

// Runs the routine to its end (or run.duration_s, at most 120 s of twin time, per run), rows
// to `trace` (identify_columns()). The outcome is the last run's.
IdentifyOutcome run_identify(const Scenario& scenario, TraceSink& trace,
                             const IdentifyRepeat& repeat = {});

// The twin's true axis model: its own geometry, gas, valve, mass, overlap and friction
// where the data sheet has only nominal ones (host side only: a judge's or a diagnostic's
// figure, never what the unit is given).
fw::control::PneumaticAxisModel<IdentifyReal> true_axis_model(const Scenario& scenario);

// The twin's true values of what the routine identifies (host side only).
nlohmann::json true_axis_values(const Scenario& scenario,
                                const std::vector<double>& frequency_positions_m);

}  // namespace servopneu::sim
