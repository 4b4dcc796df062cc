#pragma once
// The firmware unit as the host builds it (float, every law of the LawBank) and its
// configuration from a scenario, shared by the offline closed loop and the real-time twin.
#include "firmware/control/law_bank.hpp"
#include "firmware/unit/positioning_unit.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {

using SimUnit = fw::unit::PositioningUnit<float, fw::control::LawBank<float>>;

// Applies [controller], [sensor] and [demand] through the unit's own range checks; throws
// ScenarioError naming the scenario and the refused parameter when the unit refuses them.
void configure_unit(const Scenario& scenario, SimUnit& unit);

}  // namespace servopneu::sim
