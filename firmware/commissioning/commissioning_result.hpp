#pragma once
// What the commissioning routine reports: its status, the movement test's verdict (one
// code per installation fault, each with its text), the identified figures and the axis
// model the product law schedules its gains on, filled from them.
#include <cstdint>

#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::commissioning {

enum class CommissioningStatus : std::uint8_t { idle, running, done, error };

// Stable numbers: the unit's registers and its documentation will carry them.
enum class CommissioningError : std::uint16_t {
  none = 0,
  tubing_swapped = 1,            // a positive command fills chamber B: the piston moves back
  sensor_reversed = 2,           // the position moves against the pressure force
  direction_reversed = 3,        // no pressure sensors: tubing swapped or sensor reversed
  valve_not_responding = 4,      // pressures do not change: valve not connected or powered
  supply_missing = 5,            // the exhausting chamber drains, the fed one does not rise
  no_motion = 6,                 // no pressure sensors: no motion at the test command
  axis_blocked = 7,              // pressures respond, the piston does not move
  pressure_sensors_swapped = 8,  // motion follows the command, the pressure force opposes it
  soft_limit = 9,                // the position left the soft limits
  start_outside_range = 10,      // the piston is not inside the soft limits with room to test
  identification_failed = 11,    // a fit had too little motion or inconsistent data
  aborted = 12,                  // halt, quick stop or a fault stopped the routine
  invalid_config = 13,           // soft limits, model or test settings refused
};

constexpr const char* error_text(CommissioningError e) {
  switch (e) {
    case CommissioningError::none:
      return "no error";
    case CommissioningError::tubing_swapped:
      return "tubing swapped: a positive command moves the piston backwards and fills chamber B; "
             "swap the tubes on valve ports 2 and 4";
    case CommissioningError::sensor_reversed:
      return "position sensor counts the wrong way: the piston moves with the pressure force, the "
             "reading against it; swap the encoder's A/B lines or reverse the sensor direction";
    case CommissioningError::direction_reversed:
      return "direction reversed: a positive command moves the reading backwards (tubing swapped "
             "or sensor counting the wrong way; pressure sensors would tell which)";
    case CommissioningError::valve_not_responding:
      return "valve not responding: no chamber pressure changes under the test command; check the "
             "valve's cable and its 24 V supply";
    case CommissioningError::supply_missing:
      return "supply missing: a chamber exhausts but the fed chamber does not rise; check the "
             "compressed-air supply and the valve's port 1";
    case CommissioningError::no_motion:
      return "no motion at the test command: valve not connected, supply missing or axis blocked";
    case CommissioningError::axis_blocked:
      return "axis blocked: the chamber pressures respond but the piston does not move";
    case CommissioningError::pressure_sensors_swapped:
      return "pressure sensors swapped: the motion follows the command but the measured pressure "
             "force opposes it; swap the A and B pressure sensors";
    case CommissioningError::soft_limit:
      return "soft limit: the position left the soft limits during commissioning";
    case CommissioningError::start_outside_range:
      return "start outside range: move the piston inside the soft limits, away from the ends";
    case CommissioningError::identification_failed:
      return "identification failed: too little motion or inconsistent data for a fit";
    case CommissioningError::aborted:
      return "aborted by halt, quick stop or a fault";
    case CommissioningError::invalid_config:
      return "invalid commissioning settings (soft limits, model or test commands)";
  }
  return "unknown";
}

// One identification position of the natural-frequency test.
template <typename Real = float>
struct FrequencyPoint {
  Real position_m = 0;
  Real natural_frequency_rad_s = 0;
  Real stiffness_n_per_m = 0;  // from the pressures (0 without pressure sensors)
};

template <typename Real = float>
struct IdentifiedFigures {
  static constexpr int kLevels = 3;
  static constexpr int kFrequencyPoints = 3;
  bool has_pressures = false;
  // Movement test.
  Real movement_test_travel_m = 0;  // largest |excursion| from the start during the test
  // Valve: commands where the velocity line crosses zero, per direction (u units).
  Real overlap_positive = 0;
  Real overlap_negative = 0;
  Real overlap = 0;      // mean of the two
  Real null_offset = 0;  // the middle between the two (the spool's true closed centre)
  // Static ramp: the command at which the piston broke away, per direction.
  Real breakaway_command_positive = 0;
  Real breakaway_command_negative = 0;
  // Friction. From the pressures when there are sensors, else from the commands (the
  // force the ramp built up beyond the overlap, through the model's K_q).
  Real breakaway_friction_n = 0;
  Real coulomb_friction_n = 0;          // 0 without pressure sensors (not separable)
  Real viscous_friction_n_s_per_m = 0;  // pressures only
  Real load_force_n = 0;                // pressures only: the steady external load
  // Velocity per direction against command: the levels run and the fitted gain K_v (m/s
  // per unit command beyond the overlap, rescaled to [0, 1] like the model's).
  Real command_positive[kLevels] = {};
  Real velocity_positive_m_s[kLevels] = {};
  Real command_negative[kLevels] = {};
  Real velocity_negative_m_s[kLevels] = {};
  Real velocity_gain_positive_m_s = 0;
  Real velocity_gain_negative_m_s = 0;
  // Full-command burst at mid-stroke.
  Real max_acceleration_m_s2 = 0;
  Real max_deceleration_m_s2 = 0;
  FrequencyPoint<Real> frequency[kFrequencyPoints] = {};
  Real moving_mass_kg = 0;
  bool mass_from_pressures = false;
};

template <typename Real = float>
struct CommissioningResult {
  CommissioningStatus status = CommissioningStatus::idle;
  CommissioningError error = CommissioningError::none;
  IdentifiedFigures<Real> figures;
  // The nominal model given to the routine with the identified fields replaced: moving
  // mass, valve overlap, friction, valve conductance (from the velocity gain).
  control::PneumaticAxisModel<Real> model;
};

}  // namespace servopneu::fw::commissioning
