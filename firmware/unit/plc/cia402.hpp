#pragma once
// The CiA 402 (IEC 61800-7-201) power state machine, driven by the controlword.
// Transition numbers in comments are the standard's. One transition at most per tick:
// the PLC holds the controlword, so "switch on + enable operation" (0x0F written in
// Ready to switch on) passes 3 and then 4 on consecutive ticks, as the standard allows.
#include <cstdint>

namespace servopneu::fw::unit {

enum class DriveState : std::uint8_t {
  not_ready_to_switch_on,
  switch_on_disabled,
  ready_to_switch_on,
  switched_on,
  operation_enabled,
  quick_stop_active,
  fault_reaction_active,
  fault,
};

// Controlword bits (CiA 402 / IEC 61800-7-201, object 0x6040; docs/plc.md).
namespace cw {
inline constexpr std::uint16_t switch_on = 1u << 0;
inline constexpr std::uint16_t enable_voltage = 1u << 1;
inline constexpr std::uint16_t quick_stop_n = 1u << 2;  // active low
inline constexpr std::uint16_t enable_operation = 1u << 3;
inline constexpr std::uint16_t new_set_point = 1u << 4;
inline constexpr std::uint16_t change_set_immediately = 1u << 5;
inline constexpr std::uint16_t relative = 1u << 6;
inline constexpr std::uint16_t fault_reset = 1u << 7;
inline constexpr std::uint16_t halt = 1u << 8;
}  // namespace cw

// Statusword bits (CiA 402 / IEC 61800-7-201, object 0x6041; docs/plc.md).
namespace sw {
inline constexpr std::uint16_t ready_to_switch_on = 1u << 0;
inline constexpr std::uint16_t switched_on = 1u << 1;
inline constexpr std::uint16_t operation_enabled = 1u << 2;
inline constexpr std::uint16_t fault = 1u << 3;
inline constexpr std::uint16_t voltage_enabled = 1u << 4;
inline constexpr std::uint16_t quick_stop_n = 1u << 5;  // 1 = quick stop not active
inline constexpr std::uint16_t switch_on_disabled = 1u << 6;
inline constexpr std::uint16_t warning = 1u << 7;
inline constexpr std::uint16_t remote = 1u << 9;
inline constexpr std::uint16_t target_reached = 1u << 10;
inline constexpr std::uint16_t internal_limit_active = 1u << 11;
inline constexpr std::uint16_t set_point_acknowledge = 1u << 12;
inline constexpr std::uint16_t following_error = 1u << 13;
// Manufacturer-specific (CiA 402 leaves bits 14-15 to the manufacturer): in force mode
// (mode -3) the force loop drives the valve (docs/plc.md "Force mode").
inline constexpr std::uint16_t force_control_active = 1u << 14;
}  // namespace sw

enum class Command : std::uint8_t {
  none,  // bit 7 set: fault reset is an edge event, not a state command
  shutdown,
  switch_on,  // also "disable operation" when in Operation enabled
  enable_operation,
  disable_voltage,
  quick_stop,
};

// The standard's command table (bits 7, 3, 2, 1, 0); disable voltage and quick stop win
// over the others because their bits are the ones that remove power.
constexpr Command decode_command(std::uint16_t controlword) {
  if (controlword & cw::fault_reset) return Command::none;
  if (!(controlword & cw::enable_voltage)) return Command::disable_voltage;
  if (!(controlword & cw::quick_stop_n)) return Command::quick_stop;
  if (!(controlword & cw::switch_on)) return Command::shutdown;
  if (!(controlword & cw::enable_operation)) return Command::switch_on;
  return Command::enable_operation;
}

// The state bits of the statusword (0-6), exactly as CiA 402 decodes them (docs/plc.md).
// Bit 4 (valve powered) is set while the unit owns the valve command; bit 5 is clear
// only in Quick stop active.
constexpr std::uint16_t state_bits(DriveState state) {
  using namespace sw;
  switch (state) {
    case DriveState::not_ready_to_switch_on:
      return quick_stop_n;
    case DriveState::switch_on_disabled:
      return switch_on_disabled | quick_stop_n;
    case DriveState::ready_to_switch_on:
      return ready_to_switch_on | quick_stop_n | voltage_enabled;
    case DriveState::switched_on:
      return ready_to_switch_on | switched_on | quick_stop_n | voltage_enabled;
    case DriveState::operation_enabled:
      return ready_to_switch_on | switched_on | operation_enabled | quick_stop_n | voltage_enabled;
    case DriveState::quick_stop_active:
      return ready_to_switch_on | switched_on | operation_enabled | voltage_enabled;
    case DriveState::fault_reaction_active:
      return ready_to_switch_on | switched_on | operation_enabled | fault | quick_stop_n;
    case DriveState::fault:
      return fault | quick_stop_n;
  }
  return 0;
}

// Whether the controller drives the valve in this state (else: the safe command).
constexpr bool controller_active(DriveState state) {
  return state == DriveState::operation_enabled || state == DriveState::quick_stop_active;
}

class Cia402StateMachine {
 public:
  struct Inputs {
    std::uint16_t controlword = 0;
    bool initialised = false;          // transition 1: self test done, sensor readable
    bool fault_detected = false;       // a monitor tripped this tick (transition 13)
    bool fault_cause_present = false;  // some fault condition still holds (refuses 15)
    bool fault_reaction_done = false;  // transition 14
    bool quick_stop_done = false;      // axis at rest after the quick-stop ramp (12)
    bool quick_stop_stays = false;     // quick stop option code 5-8: stay, allow 16
  };

  DriveState state() const { return state_; }

  // Forces Fault reaction active from any state but Fault (transition 13).
  void enter_fault_reaction() {
    if (state_ != DriveState::fault) state_ = DriveState::fault_reaction_active;
  }

  DriveState step(const Inputs& in) {
    const bool reset_edge =
        (in.controlword & cw::fault_reset) && !(last_controlword_ & cw::fault_reset);
    last_controlword_ = in.controlword;
    if (in.fault_detected) {
      enter_fault_reaction();
      return state_;
    }
    const Command command = decode_command(in.controlword);
    switch (state_) {
      case DriveState::not_ready_to_switch_on:
        if (in.initialised) state_ = DriveState::switch_on_disabled;  // 1
        break;
      case DriveState::switch_on_disabled:
        if (command == Command::shutdown) state_ = DriveState::ready_to_switch_on;  // 2
        break;
      case DriveState::ready_to_switch_on:
        if (command == Command::switch_on || command == Command::enable_operation) {
          state_ = DriveState::switched_on;  // 3
        } else if (command == Command::disable_voltage || command == Command::quick_stop) {
          state_ = DriveState::switch_on_disabled;  // 7
        }
        break;
      case DriveState::switched_on:
        if (command == Command::enable_operation) {
          state_ = DriveState::operation_enabled;  // 4
        } else if (command == Command::shutdown) {
          state_ = DriveState::ready_to_switch_on;  // 6
        } else if (command == Command::disable_voltage || command == Command::quick_stop) {
          state_ = DriveState::switch_on_disabled;  // 10
        }
        break;
      case DriveState::operation_enabled:
        if (command == Command::switch_on) {
          state_ = DriveState::switched_on;  // 5
        } else if (command == Command::shutdown) {
          state_ = DriveState::ready_to_switch_on;  // 8
        } else if (command == Command::disable_voltage) {
          state_ = DriveState::switch_on_disabled;  // 9
        } else if (command == Command::quick_stop) {
          state_ = DriveState::quick_stop_active;  // 11
        }
        break;
      case DriveState::quick_stop_active:
        if (command == Command::disable_voltage || (in.quick_stop_done && !in.quick_stop_stays)) {
          state_ = DriveState::switch_on_disabled;  // 12
        } else if (in.quick_stop_done && in.quick_stop_stays &&
                   command == Command::enable_operation) {
          state_ = DriveState::operation_enabled;  // 16
        }
        break;
      case DriveState::fault_reaction_active:
        if (in.fault_reaction_done) state_ = DriveState::fault;  // 14
        break;
      case DriveState::fault:
        if (reset_edge && !in.fault_cause_present) state_ = DriveState::switch_on_disabled;  // 15
        break;
    }
    return state_;
  }

 private:
  DriveState state_ = DriveState::not_ready_to_switch_on;
  std::uint16_t last_controlword_ = 0;
};

}  // namespace servopneu::fw::unit
