#pragma once
// The CiA 402 error codes (object 0x603F) the unit reports, as a dictionary: code, name,
// the text the page and the docs show, and how the unit leaves Operation enabled on it
// (docs/plc.md "Faults and the safe state"). internal_software is the project's extension
// for a NaN/inf caught inside the control loop (CiA 301 class 0x61xx, "internal
// software"). A new code is one enumerator and one row of kErrorCodes.
#include <cstddef>
#include <cstdint>

#include "firmware/commissioning/commissioning_result.hpp"

namespace servopneu::fw::unit {

enum class ErrorCode : std::uint16_t {
  none = 0x0000,
  supply_pressure_low = 0x3120,
  parameter_error = 0x6320,
  internal_software = 0x6100,
  position_sensor = 0x7305,
  communication_watchdog = 0x8130,
  following_error = 0x8611,
  // The commissioning movement test's installation faults (manufacturer-specific 0xFF00 +
  // the routine's own code, firmware/commissioning/commissioning_result.hpp).
  tubing_swapped = 0xFF01,
  sensor_reversed = 0xFF02,
  direction_reversed = 0xFF03,
  valve_not_responding = 0xFF04,
  supply_missing = 0xFF05,
  no_motion = 0xFF06,
  axis_blocked = 0xFF07,
  pressure_sensors_swapped = 0xFF08,
  // An absolute move (Profile Position or a record) while homing.required = 1 and the unit
  // is not homed (docs/plc.md "Homing").
  homing_required = 0xFF10,
  // Force mode (mode -3, docs/plc.md "Force mode"): the piston went beyond the permitted
  // stroke while pressing (the workpiece is missing), a press started (or running)
  // without chamber pressure readings, and a press whose force the supply cannot give.
  force_stroke_exceeded = 0xFF20,
  force_without_pressure_sensors = 0xFF21,
  force_out_of_reach = 0xFF22,
};

// The unit's error code of a movement-test verdict, or none for a routine error that is
// no installation fault (soft limit, identification failed, aborted, ...).
constexpr ErrorCode installation_fault_code(commissioning::CommissioningError e) {
  const auto code = static_cast<std::uint16_t>(e);
  using commissioning::CommissioningError;
  const auto last = static_cast<std::uint16_t>(CommissioningError::pressure_sensors_swapped);
  return code >= 1 && code <= last ? static_cast<ErrorCode>(0xFF00u + code) : ErrorCode::none;
}

// How the unit leaves Operation enabled on a fault. Most faults mean the loop can no
// longer be trusted (sensor, NaN, runaway), so the valve goes to its safe command in the
// same tick. A lost PLC link leaves sensor and controller healthy: the unit brakes on
// the quick-stop ramp first (CiA 402 fault reaction "quick stop, then fault").
enum class FaultReaction : std::uint8_t { immediate_safe_state, quick_stop_then_safe_state };

constexpr const char* reaction_name(FaultReaction reaction) {
  return reaction == FaultReaction::quick_stop_then_safe_state ? "quick stop, then safe state"
                                                               : "safe state in the same tick";
}

struct ErrorInfo {
  ErrorCode code;
  const char* name;  // the enumerator's name
  const char* text;  // what the page shows
  FaultReaction reaction;
  const char* cause;  // what trips it (docs/plc.md "Faults and the safe state")
  const char* reset;  // what clears it
};

inline constexpr ErrorInfo kErrorCodes[] = {
    {ErrorCode::none, "none", "no error", FaultReaction::immediate_safe_state, "no fault latched",
     "-"},
    {ErrorCode::following_error, "following_error", "following error",
     FaultReaction::immediate_safe_state,
     "`|y_d - y|` beyond the following error window (holding 13-14) for its timeout (holding 15)",
     "bit 7 edge once below the window"},
    {ErrorCode::position_sensor, "position_sensor", "position sensor fault",
     FaultReaction::immediate_safe_state,
     "illegal quadrature transitions, SSI frame errors (no frame, stuck line, alarm bit, out of "
     "range, implausible jump), a frozen reading while the valve drives hard, an implausible "
     "reading (a run of ticks whose change implies more than 500 m/s^2: noise the decoder counts "
     "as legal edges)",
     "bit 7 edge once the sensor reads good again"},
    {ErrorCode::communication_watchdog, "communication_watchdog", "communication watchdog",
     FaultReaction::quick_stop_then_safe_state,
     "no valid PLC request for holding 16 ms while Operation enabled", "bit 7 edge"},
    {ErrorCode::supply_pressure_low, "supply_pressure_low", "supply pressure too low",
     FaultReaction::immediate_safe_state,
     "with pressure sensors: the higher chamber pressure below the minimum while driving",
     "bit 7 edge"},
    {ErrorCode::parameter_error, "parameter_error", "parameter error (stored set invalid)",
     FaultReaction::immediate_safe_state,
     "a stored or written parameter set that fails the range checks (no Operation enabled)",
     "bit 7 edge after a valid set"},
    {ErrorCode::internal_software, "internal_software",
     "internal software (NaN or infinity in the loop)", FaultReaction::immediate_safe_state,
     "NaN or infinity anywhere in the loop; it never reaches the valve", "bit 7 edge"},
#define SERVOPNEU_INSTALLATION_FAULT(NAME)                                                      \
  {                                                                                             \
    ErrorCode::NAME, #NAME, commissioning::error_text(commissioning::CommissioningError::NAME), \
        FaultReaction::immediate_safe_state,                                                    \
        "the commissioning movement test (mode -1); latched: an enable in mode 1 faults again", \
        "bit 7 edge; the latch: a movement test passed in mode -1"                              \
  }
    SERVOPNEU_INSTALLATION_FAULT(tubing_swapped),
    SERVOPNEU_INSTALLATION_FAULT(sensor_reversed),
    SERVOPNEU_INSTALLATION_FAULT(direction_reversed),
    SERVOPNEU_INSTALLATION_FAULT(valve_not_responding),
    SERVOPNEU_INSTALLATION_FAULT(supply_missing),
    SERVOPNEU_INSTALLATION_FAULT(no_motion),
    SERVOPNEU_INSTALLATION_FAULT(axis_blocked),
    SERVOPNEU_INSTALLATION_FAULT(pressure_sensors_swapped),
#undef SERVOPNEU_INSTALLATION_FAULT
    {ErrorCode::homing_required, "homing_required",
     "absolute move refused: not homed (home in mode 6 first)", FaultReaction::immediate_safe_state,
     "an absolute set-point or record while homing.required = 1 and the unit is not homed; the "
     "move does not start",
     "bit 7 edge; then home (mode 6) or move relatively"},
    {ErrorCode::force_stroke_exceeded, "force_stroke_exceeded",
     "force mode: permitted stroke exceeded (workpiece missing?)",
     FaultReaction::immediate_safe_state,
     "while pressing in mode -3 the piston travelled farther than force.stroke from where the "
     "press began",
     "bit 7 edge; check the workpiece, then approach and press again"},
    {ErrorCode::force_without_pressure_sensors, "force_without_pressure_sensors",
     "force mode refused: no chamber pressure readings (axis without pressure sensors)",
     FaultReaction::immediate_safe_state,
     "a press started in mode -3 (or a force record) on an axis that delivers no valid "
     "pressure readings, or the readings lost while pressing; the press does not start",
     "bit 7 edge; fit pressure sensors or use a position mode"},
    {ErrorCode::force_out_of_reach, "force_out_of_reach",
     "force mode refused: the force is beyond what the supply can give",
     FaultReaction::immediate_safe_state,
     "a press started in mode -3 (or a force record) whose force exceeds (supply - atmosphere) "
     "times the pressing side's area, from the axis model (axis_model.supply, bore, "
     "rod); the press does not start",
     "bit 7 edge; lower force.target (or the record's force) or raise the supply"},
};

inline constexpr std::size_t kErrorCodeCount = sizeof kErrorCodes / sizeof kErrorCodes[0];

// The row of `code`, or nullptr for a code the unit never reports.
constexpr const ErrorInfo* find_error(ErrorCode code) {
  for (const ErrorInfo& e : kErrorCodes) {
    if (e.code == code) return &e;
  }
  return nullptr;
}

constexpr const char* error_text(ErrorCode code) {
  const ErrorInfo* e = find_error(code);
  return e != nullptr ? e->text : "unknown error code";
}

constexpr FaultReaction reaction_for(ErrorCode code) {
  const ErrorInfo* e = find_error(code);
  return e != nullptr ? e->reaction : FaultReaction::immediate_safe_state;
}

}  // namespace servopneu::fw::unit
