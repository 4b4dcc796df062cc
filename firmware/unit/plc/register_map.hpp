#pragma once
// The Modbus register map (docs/plc.md: holding 0-17 and input 0-13 of the PLC interface,
// and the project's extensions: holding 100, the parameter objects' blocks from 1000,
// input 100..), as pure
// functions over a unit. Both the Modbus server and the operating window call these, so
// the range checks exist once. Every function returns a Modbus exception code; a write is
// all or nothing: it is decoded into copies, checked as a whole, then committed.
//
// Check order follows the Modbus application protocol (V1.1b3, 6.3/6.4/6.12): quantity
// (03), then address range (02), then values (03).
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "firmware/unit/parameters/parameter_registers.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "firmware/unit/plc/register_codec.hpp"
#include "firmware/unit/unit_snapshot.hpp"

#include "firmware/unit/plc/input_registers.hpp"
#include "firmware/unit/plc/plc_holding.hpp"
#include "firmware/unit/plc/register_access.hpp"

namespace servopneu::fw::unit {

namespace detail {

// What a holding address is: one of the PLC objects 0-17, the parameter command 100, a
// word of a parameter object (found by a binary search of the address-sorted table), or
// nothing (exception 02: the gaps between objects and blocks are not mapped).
enum class HoldingKind : std::uint8_t { none, plc, command, parameter };
struct HoldingSlot {
  HoldingKind kind = HoldingKind::none;
  std::uint16_t index = 0;  // PLC register, or parameter object
  std::uint16_t word = 0;   // of the parameter object's two registers
};

template <typename Real>
constexpr HoldingSlot holding_slot(std::uint32_t addr) {
  if (addr < regs::kHoldingPlcCount) {
    return {HoldingKind::plc, static_cast<std::uint16_t>(addr), 0};
  }
  if (addr == regs::kHoldingParamCommand) return {HoldingKind::command, 0, 0};
  const int k = dictionary::find_by_address(kParameterTable<Real>, addr);
  if (k < 0) return {};
  return {HoldingKind::parameter, static_cast<std::uint16_t>(k),
          static_cast<std::uint16_t>(addr - kParameterTable<Real>[k].address)};
}

template <typename Real>
bool holding_range_mapped(std::uint32_t addr, std::uint32_t count) {
  for (std::uint32_t a = addr; a < addr + count; ++a) {
    if (holding_slot<Real>(a).kind == HoldingKind::none) return false;
  }
  return true;
}

// A parameter object a write touches: its two registers, current value overlaid with
// the words written.
struct TouchedParameter {
  std::uint16_t index;
  std::uint16_t regs[2];
};

}  // namespace detail

template <RegisterUnit Unit>
ModbusException read_holding(Unit& unit, std::uint16_t addr, std::uint16_t count,
                             std::uint16_t* out, RequestOrigin origin = RequestOrigin::plc) {
  using Real = typename Unit::real_type;
  if (count == 0 || count > regs::kMaxReadCount) return ModbusException::illegal_data_value;
  if (!detail::holding_range_mapped<Real>(addr, count))
    return ModbusException::illegal_data_address;
  std::uint16_t plc_image[regs::kHoldingPlcCount];
  detail::encode_plc(unit.plc(), plc_image);
  for (std::uint32_t i = 0; i < count; ++i) {
    const detail::HoldingSlot slot = detail::holding_slot<Real>(addr + i);
    switch (slot.kind) {
      case detail::HoldingKind::plc:
        out[i] = plc_image[slot.index];
        break;
      case detail::HoldingKind::command:
        out[i] = unit.parameter_command_status();
        break;
      case detail::HoldingKind::parameter: {
        std::uint16_t value[2];
        encode_parameter(kParameterTable<Real>[slot.index], unit.parameters(), value);
        out[i] = value[slot.word];
        break;
      }
      case detail::HoldingKind::none:
        return ModbusException::illegal_data_address;  // checked above already
    }
  }
  if (feeds_watchdog(origin)) unit.note_valid_request();
  return ModbusException::none;
}

template <RegisterUnit Unit>
ModbusException write_holding(Unit& unit, std::uint16_t addr, std::uint16_t count,
                              const std::uint16_t* values,
                              RequestOrigin origin = RequestOrigin::plc) {
  using Real = typename Unit::real_type;
  if (count == 0 || count > regs::kMaxWriteCount) return ModbusException::illegal_data_value;
  if (!detail::holding_range_mapped<Real>(addr, count))
    return ModbusException::illegal_data_address;
  std::uint16_t plc_image[regs::kHoldingPlcCount];
  detail::encode_plc(unit.plc(), plc_image);
  bool plc_touched = false;
  bool command_touched = false;
  std::uint16_t command_raw = 0;
  // A write of n registers touches at most n / 2 + 1 parameter objects.
  detail::TouchedParameter touched[regs::kMaxWriteCount / 2 + 1];
  std::size_t touched_count = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const detail::HoldingSlot slot = detail::holding_slot<Real>(addr + i);
    switch (slot.kind) {
      case detail::HoldingKind::plc:
        plc_image[slot.index] = values[i];
        plc_touched = true;
        break;
      case detail::HoldingKind::command:
        command_raw = values[i];
        command_touched = true;
        break;
      case detail::HoldingKind::parameter:
        if (touched_count == 0 || touched[touched_count - 1].index != slot.index) {
          auto& t = touched[touched_count++];
          t.index = slot.index;
          encode_parameter(kParameterTable<Real>[slot.index], unit.parameters(), t.regs);
        }
        touched[touched_count - 1].regs[slot.word] = values[i];
        break;
      case detail::HoldingKind::none:
        return ModbusException::illegal_data_address;  // checked above already
    }
  }
  const bool params_touched = touched_count > 0;
  if ((params_touched || command_touched) &&
      (!unit.parameters_writable() || origin == RequestOrigin::plc_broadcast)) {
    return ModbusException::illegal_data_value;
  }
  PlcObjects plc = unit.plc();
  if (plc_touched && !detail::decode_plc(plc_image, plc)) {
    return ModbusException::illegal_data_value;
  }
  ParameterCommand command = ParameterCommand::none;
  if (command_touched) {
    if (command_raw > static_cast<std::uint16_t>(ParameterCommand::factory_defaults)) {
      return ModbusException::illegal_data_value;
    }
    command = static_cast<ParameterCommand>(command_raw);
  }
  UnitParameters<Real> params = unit.parameters();
  if (params_touched) {
    // A selector (smc.configuration) writes its preset first, so that the values written
    // with it override the preset.
    for (std::size_t t = 0; t < touched_count; ++t) {
      const auto& d = kParameterTable<Real>[touched[t].index];
      if (d.apply_preset == nullptr) continue;
      if (!decode_parameter(d, touched[t].regs, params)) return ModbusException::illegal_data_value;
      d.apply_preset(params, d.get(params));
    }
    for (std::size_t t = 0; t < touched_count; ++t) {
      if (!decode_parameter(kParameterTable<Real>[touched[t].index], touched[t].regs, params)) {
        return ModbusException::illegal_data_value;
      }
    }
    if (!parameters_valid(params)) return ModbusException::illegal_data_value;
  }
  // Everything checked: commit. set_parameters re-checks, and also refuses a cycle_time
  // the host does not tick at (the one rule that depends on the target, not the set).
  if (params_touched && !unit.set_parameters(params)) return ModbusException::illegal_data_value;
  if (plc_touched) unit.set_plc(plc);
  if (command != ParameterCommand::none) unit.request_parameter_command(command);
  if (feeds_watchdog(origin)) unit.note_valid_request();
  return ModbusException::none;
}

}  // namespace servopneu::fw::unit
