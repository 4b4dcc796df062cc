#pragma once
// The PLC's side of CiA 402 (IEC 61800-7-201): what a master writes to drive the unit.
// "Enable", "move to X", "halt", "quick stop", "fault reset" and "start a routine" (commissioning,
// homing, records) become the controlword sequence and the set-point handshake (controlword bit 4
// up, statusword bit 12 answers, bit 4 down), stepped once per tick on the statusword the unit
// reported. Used by the scenarios' virtual PLC (sim/virtual_plc.cpp) and the operating window's
// unit link (io/web/unit_link.cpp); docs/plc.md describes the same sequences for a PLC program.
// Dependency-free, no heap: a PLC-side helper that any host can carry.
#include <cstdint>

#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/plc/plc_objects.hpp"

namespace servopneu::fw::unit {

// The standard's commands as controlwords (bits 7, 3, 2, 1, 0; decode_command's table).
namespace cw_command {
inline constexpr std::uint16_t disable_voltage = 0;
inline constexpr std::uint16_t quick_stop = cw::enable_voltage;                      // 0x02
inline constexpr std::uint16_t shutdown = cw::enable_voltage | cw::quick_stop_n;     // 0x06
inline constexpr std::uint16_t switch_on = shutdown | cw::switch_on;                 // 0x07
inline constexpr std::uint16_t enable_operation = switch_on | cw::enable_operation;  // 0x0F
}  // namespace cw_command

// The drive state a statusword shows: the standard's decoding table, i.e. the inverse of
// state_bits(). Four states are told apart by bits 0-3 and 6, the others need bit 5 too.
constexpr DriveState decode_drive_state(std::uint16_t statusword) {
  constexpr std::uint16_t kShort = sw::ready_to_switch_on | sw::switched_on |
                                   sw::operation_enabled | sw::fault |
                                   sw::switch_on_disabled;    // 0x4F
  constexpr std::uint16_t kLong = kShort | sw::quick_stop_n;  // 0x6F
  constexpr DriveState kStates[] = {
      DriveState::not_ready_to_switch_on, DriveState::switch_on_disabled,
      DriveState::ready_to_switch_on,     DriveState::switched_on,
      DriveState::operation_enabled,      DriveState::quick_stop_active,
      DriveState::fault_reaction_active,  DriveState::fault,
  };
  for (const DriveState state : kStates) {
    const bool short_mask =
        state == DriveState::not_ready_to_switch_on || state == DriveState::switch_on_disabled ||
        state == DriveState::fault_reaction_active || state == DriveState::fault;
    const std::uint16_t mask = short_mask ? kShort : kLong;
    if ((statusword & mask) == (state_bits(state) & mask)) return state;
  }
  return DriveState::not_ready_to_switch_on;  // no state of the table: wait as at power-up
}

// One Profile Position set-point as the master issues it.
struct MasterSetPoint {
  std::int32_t target_position_nm = 0;  // 0x607A
  bool relative = false;                // controlword bit 6
  bool change_set_immediately = true;   // controlword bit 5
  // With the profile: 0x6081/0x6083/0x6084 written with the target (0 = the unit's maximum);
  // without it the unit keeps the profile it holds.
  bool with_profile = false;
  std::uint32_t profile_velocity_um_s = 0;
  std::uint32_t profile_acceleration_um_s2 = 0;
  std::uint32_t profile_deceleration_um_s2 = 0;
};

enum class MasterProgress : std::uint8_t {
  busy,     // call again next tick with the new statusword
  done,     // the unit is where the command wanted it
  refused,  // not possible from this state (e.g. enable in Fault, a move while not enabled)
};

// Each command is called once per tick, with the statusword of the unit's last tick, until
// it returns done or refused; it leaves in `plc` the objects the PLC holds from now on (an
// in-process PLC hands them over as they are, a Modbus master writes what changed). A
// command leaves every object it does not own as it found it.
class Cia402Master {
 public:
  // Towards Operation enabled, one transition per tick: Shutdown in Switch on disabled,
  // Switch on in Ready to switch on, Enable operation in Switched on (and in Quick stop
  // active, which returns to Operation enabled, or through Switch on disabled once the
  // ramp has ended). Refused in Fault and Fault reaction active: reset first.
  MasterProgress enable(std::uint16_t statusword, PlcObjects& plc) const {
    switch (decode_drive_state(statusword)) {
      case DriveState::switch_on_disabled:
        plc.controlword = cw_command::shutdown;
        return MasterProgress::busy;
      case DriveState::ready_to_switch_on:
        plc.controlword = cw_command::switch_on;
        return MasterProgress::busy;
      case DriveState::switched_on:
      case DriveState::quick_stop_active:
        plc.controlword = cw_command::enable_operation;
        return MasterProgress::busy;
      case DriveState::operation_enabled:
        return MasterProgress::done;
      case DriveState::not_ready_to_switch_on:
        return MasterProgress::busy;  // self test: nothing to command yet
      case DriveState::fault_reaction_active:
      case DriveState::fault:
        return MasterProgress::refused;
    }
    return MasterProgress::refused;
  }

  // Shutdown: the valve unpowered, the drive in Ready to switch on.
  MasterProgress disable(std::uint16_t statusword, PlcObjects& plc) const {
    const DriveState state = decode_drive_state(statusword);
    if (state == DriveState::fault || state == DriveState::fault_reaction_active)
      return MasterProgress::refused;
    plc.controlword = cw_command::shutdown;
    return state == DriveState::ready_to_switch_on ? MasterProgress::done : MasterProgress::busy;
  }

  // Quick stop: the unit brakes on its quick-stop ramp; done in Quick stop active (or in
  // Switch on disabled once the ramp has ended, quick stop option 1-3).
  MasterProgress quick_stop(std::uint16_t statusword, PlcObjects& plc) const {
    const DriveState state = decode_drive_state(statusword);
    if (state == DriveState::fault || state == DriveState::fault_reaction_active)
      return MasterProgress::refused;
    plc.controlword = cw_command::quick_stop;
    return state == DriveState::quick_stop_active || state == DriveState::switch_on_disabled
               ? MasterProgress::done
               : MasterProgress::busy;
  }

  // Halt (bit 8): the demand brakes and holds while set; the rest of the controlword stays.
  static void halt(bool on, PlcObjects& plc) {
    plc.controlword =
        static_cast<std::uint16_t>(on ? plc.controlword | cw::halt : plc.controlword & ~cw::halt);
  }

  // Fault reset: bit 7 low (the reset is its rising edge, so a bit left high is cleared
  // first), then high, held until the statusword's fault bit clears, then low again; done
  // in Switch on disabled. Busy for as long as the fault's cause is present.
  MasterProgress fault_reset(std::uint16_t statusword, PlcObjects& plc) {
    switch (reset_phase_) {
      case ResetPhase::idle:
        plc.controlword = cw_command::disable_voltage;  // bit 7 low
        reset_phase_ = ResetPhase::edge;
        return MasterProgress::busy;
      case ResetPhase::edge:
        plc.controlword = cw::fault_reset;
        reset_phase_ = ResetPhase::wait_cleared;
        return MasterProgress::busy;
      case ResetPhase::wait_cleared:
        if (statusword & sw::fault) return MasterProgress::busy;
        plc.controlword = cw_command::disable_voltage;
        reset_phase_ = ResetPhase::idle;
        return MasterProgress::done;
    }
    return MasterProgress::refused;
  }

  // A new set-point with the handshake: waits for bit 12 low (the previous set-point's
  // acknowledge gone), writes the target (and the profile) with bit 4 rising, holds bit 4
  // until bit 12 answers, then drops it: done, the move runs. A new set-point releases a
  // halt. Refused outside Operation enabled (the handshake then starts over).
  MasterProgress move(std::uint16_t statusword, const MasterSetPoint& set_point, PlcObjects& plc) {
    if (decode_drive_state(statusword) != DriveState::operation_enabled) {
      move_phase_ = MovePhase::idle;
      return MasterProgress::refused;
    }
    const bool acknowledged = (statusword & sw::set_point_acknowledge) != 0;
    if (move_phase_ == MovePhase::wait_acknowledge) {
      if (!acknowledged) return MasterProgress::busy;
      plc.controlword =
          cw_command::enable_operation;  // bit 4 down (bits 5, 6 count only at its edge)
      move_phase_ = MovePhase::idle;
      return MasterProgress::done;
    }
    if (acknowledged) {
      // The unit still shows the last set-point's acknowledge: bit 4 must be low first.
      plc.controlword = static_cast<std::uint16_t>(plc.controlword & ~cw::new_set_point);
      return MasterProgress::busy;
    }
    plc.target_position_nm = set_point.target_position_nm;
    if (set_point.with_profile) {
      plc.profile_velocity_um_s = set_point.profile_velocity_um_s;
      plc.profile_acceleration_um_s2 = set_point.profile_acceleration_um_s2;
      plc.profile_deceleration_um_s2 = set_point.profile_deceleration_um_s2;
    }
    plc.controlword = static_cast<std::uint16_t>(
        cw_command::enable_operation | cw::new_set_point |
        (set_point.change_set_immediately ? cw::change_set_immediately : 0) |
        (set_point.relative ? cw::relative : 0));
    move_phase_ = MovePhase::wait_acknowledge;
    return MasterProgress::busy;
  }

  // A routine mode started by controlword bit 4 (commissioning -1, docs/commissioning.md;
  // homing 6; record select -2, whose record number holding 17 the caller writes first):
  // the mode written, enabled if needed, then controlword bit 4 rising (low first if it was
  // left high); the statusword of the next tick is the started routine's, and bit 4 drops
  // again. Done once bit 12 shows (commissioning: the result valid; homing: attained;
  // records: the record acknowledged); refused when bit 13 (error) shows, or the unit leaves
  // Operation enabled (a fault, a disable, a quick stop: each aborts the routine).
  // routine_running() tells a caller that only starts it (and then watches the unit's
  // registers) that the routine is under way: started, bits 12 and 13 still clear.
  MasterProgress start_routine(std::int16_t mode, std::uint16_t statusword, PlcObjects& plc) {
    if (plc.mode_of_operation != mode) {
      plc.mode_of_operation = mode;
      routine_phase_ = RoutinePhase::idle;
    }
    const bool enabled = decode_drive_state(statusword) == DriveState::operation_enabled;
    const bool attained = (statusword & sw::set_point_acknowledge) != 0;  // bit 12
    const bool error = (statusword & sw::following_error) != 0;           // bit 13
    switch (routine_phase_) {
      case RoutinePhase::idle: {
        const MasterProgress e = enable(statusword, plc);
        if (e != MasterProgress::done) return e;
        plc.controlword = static_cast<std::uint16_t>(cw_command::enable_operation);  // bit 4 low
        routine_phase_ = RoutinePhase::start;
        return MasterProgress::busy;
      }
      case RoutinePhase::start:
        if (!enabled) return abandon_routine();
        plc.controlword = cw_command::enable_operation | cw::new_set_point;  // the edge
        routine_phase_ = RoutinePhase::started;
        return MasterProgress::busy;
      case RoutinePhase::started:
      case RoutinePhase::running:
        if (!enabled) return abandon_routine();
        plc.controlword = cw_command::enable_operation;  // bit 4 down: only its edge counts
        if (error) return abandon_routine();
        if (attained) {
          routine_phase_ = RoutinePhase::idle;
          return MasterProgress::done;
        }
        routine_phase_ = RoutinePhase::running;
        return MasterProgress::busy;
    }
    return MasterProgress::refused;
  }
  MasterProgress commission(std::uint16_t statusword, PlcObjects& plc) {
    return start_routine(kModeCommissioning, statusword, plc);
  }
  bool routine_running() const { return routine_phase_ == RoutinePhase::running; }

  // Gives up a fault reset or a handshake under way (the caller timed out): bit 7 or bit 4
  // low again, so that neither is left high for the next command's edge.
  void cancel(PlcObjects& plc) {
    if (reset_phase_ != ResetPhase::idle) plc.controlword = cw_command::disable_voltage;
    if (move_phase_ != MovePhase::idle || routine_phase_ != RoutinePhase::idle)
      plc.controlword = static_cast<std::uint16_t>(plc.controlword & ~cw::new_set_point);
    reset_phase_ = ResetPhase::idle;
    move_phase_ = MovePhase::idle;
    routine_phase_ = RoutinePhase::idle;
  }

  // Whether a set-point handshake is under way (bit 4 high, waiting for bit 12).
  bool awaiting_acknowledge() const { return move_phase_ == MovePhase::wait_acknowledge; }

 private:
  enum class ResetPhase : std::uint8_t { idle, edge, wait_cleared };
  enum class MovePhase : std::uint8_t { idle, wait_acknowledge };
  enum class RoutinePhase : std::uint8_t { idle, start, started, running };
  MasterProgress abandon_routine() {
    routine_phase_ = RoutinePhase::idle;
    return MasterProgress::refused;
  }
  ResetPhase reset_phase_ = ResetPhase::idle;
  MovePhase move_phase_ = MovePhase::idle;
  RoutinePhase routine_phase_ = RoutinePhase::idle;
};

}  // namespace servopneu::fw::unit
