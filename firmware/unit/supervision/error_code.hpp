#pragma once
// CiA 402 error codes (object 0x603F) the unit reports, docs/plc.md "Faults and the safe
// state". internal_software is the project's extension for a NaN/inf caught inside
// the control loop (CiA 301 class 0x61xx, "internal software").
#include <cstdint>

namespace servopneu::fw::unit {

enum class ErrorCode : std::uint16_t {
  none = 0x0000,
  supply_pressure_low = 0x3120,
  parameter_error = 0x6320,
  internal_software = 0x6100,
  position_sensor = 0x7305,
  communication_watchdog = 0x8130,
  following_error = 0x8611,
};

// How the unit leaves Operation enabled on a fault. Most faults mean the loop can no
// longer be trusted (sensor, NaN, runaway), so the valve goes to its safe command in the
// same tick. A lost PLC link leaves sensor and controller healthy: the unit brakes on
// the quick-stop ramp first (docs/plc.md: the watchdog's quick stop, then fault).
enum class FaultReaction : std::uint8_t { immediate_safe_state, quick_stop_then_safe_state };

constexpr FaultReaction reaction_for(ErrorCode code) {
  return code == ErrorCode::communication_watchdog ? FaultReaction::quick_stop_then_safe_state
                                                   : FaultReaction::immediate_safe_state;
}

}  // namespace servopneu::fw::unit
