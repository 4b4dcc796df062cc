#pragma once
// The unit's axis model (the product law schedules on it) as JSON, in SI units: what
// identified.json reports as the identification's result and what a run's summary reports
// as the model the unit used (the data sheet's until commissioning replaces it).
#include <nlohmann/json.hpp>

#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::sim {

template <typename Real>
nlohmann::json axis_model_json(const fw::control::PneumaticAxisModel<Real>& m) {
  return {{"moving_mass_kg", m.moving_mass_kg},
          {"valve_overlap", m.valve_overlap},
          {"friction_n", m.friction_n},
          {"static_friction_n", m.static_friction_n},
          {"valve_conductance_m3_per_s_pa", m.valve_conductance_m3_per_s_pa},
          {"bore_m", m.bore_m},
          {"rod_m", m.rod_m},
          {"stroke_m", m.stroke_m},
          {"dead_volume_a_m3", m.dead_volume_a_m3},
          {"dead_volume_b_m3", m.dead_volume_b_m3},
          {"supply_pa", m.supply_pa}};
}

}  // namespace servopneu::sim
