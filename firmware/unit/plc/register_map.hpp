#pragma once
// The Modbus register map (docs/plc.md: holding 0-16 and input 0-13 of the PLC interface,
// and the project's extensions: holding 100 and 110.., input 100..), as pure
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

template <typename Real>
inline constexpr std::uint16_t kHoldingParamEnd =
    static_cast<std::uint16_t>(regs::kHoldingParamBase + 2 * kParameterCount<Real>);

namespace detail {

// The holding map as one image: [0, 17) PLC objects, [17] command, then 2 per parameter.
template <typename Real>
inline constexpr std::size_t kHoldingImageSize =
    regs::kHoldingPlcCount + 1 + 2 * kParameterCount<Real>;

// Image index of a holding address, or -1 when the address is not mapped.
template <typename Real>
constexpr int holding_index(std::uint32_t addr) {
  if (addr < regs::kHoldingPlcCount) return static_cast<int>(addr);
  if (addr == regs::kHoldingParamCommand) return regs::kHoldingPlcCount;
  if (addr >= regs::kHoldingParamBase && addr < kHoldingParamEnd<Real>) {
    return static_cast<int>(regs::kHoldingPlcCount + 1 + (addr - regs::kHoldingParamBase));
  }
  return -1;
}

template <typename Real>
bool holding_range_mapped(std::uint32_t addr, std::uint32_t count) {
  for (std::uint32_t a = addr; a < addr + count; ++a) {
    if (holding_index<Real>(a) < 0) return false;
  }
  return true;
}

template <RegisterUnit Unit>
void encode_holding(const Unit& unit, std::uint16_t* image) {
  using Real = typename Unit::real_type;
  encode_plc(unit.plc(), image);
  image[regs::kHoldingPlcCount] = unit.parameter_command_status();
  for (std::size_t k = 0; k < kParameterCount<Real>; ++k) {
    encode_parameter(kParameterTable<Real>[k], unit.parameters(),
                     image + regs::kHoldingPlcCount + 1 + 2 * k);
  }
}

}  // namespace detail

template <RegisterUnit Unit>
ModbusException read_holding(Unit& unit, std::uint16_t addr, std::uint16_t count,
                             std::uint16_t* out, RequestOrigin origin = RequestOrigin::plc) {
  using Real = typename Unit::real_type;
  if (count == 0 || count > regs::kMaxReadCount) return ModbusException::illegal_data_value;
  if (!detail::holding_range_mapped<Real>(addr, count))
    return ModbusException::illegal_data_address;
  std::uint16_t image[detail::kHoldingImageSize<Real>];
  detail::encode_holding(unit, image);
  for (std::uint32_t i = 0; i < count; ++i) {
    const int index = detail::holding_index<Real>(addr + i);
    if (index < 0) return ModbusException::illegal_data_address;  // checked above already
    out[i] = image[index];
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
  std::uint16_t image[detail::kHoldingImageSize<Real>];
  detail::encode_holding(unit, image);
  bool plc_touched = false;
  bool params_touched = false;
  bool command_touched = false;
  for (std::uint32_t i = 0; i < count; ++i) {
    const int index = detail::holding_index<Real>(addr + i);
    if (index < 0) return ModbusException::illegal_data_address;  // checked above already
    image[index] = values[i];
    plc_touched |= index < regs::kHoldingPlcCount;
    command_touched |= index == regs::kHoldingPlcCount;
    params_touched |= index > regs::kHoldingPlcCount;
  }
  if ((params_touched || command_touched) &&
      (!unit.parameters_writable() || origin == RequestOrigin::plc_broadcast)) {
    return ModbusException::illegal_data_value;
  }
  PlcObjects plc = unit.plc();
  if (plc_touched && !detail::decode_plc(image, plc)) return ModbusException::illegal_data_value;
  ParameterCommand command = ParameterCommand::none;
  if (command_touched) {
    const std::uint16_t raw = image[regs::kHoldingPlcCount];
    if (raw > static_cast<std::uint16_t>(ParameterCommand::factory_defaults)) {
      return ModbusException::illegal_data_value;
    }
    command = static_cast<ParameterCommand>(raw);
  }
  UnitParameters<Real> params = unit.parameters();
  if (params_touched) {
    for (std::size_t k = 0; k < kParameterCount<Real>; ++k) {
      if (!decode_parameter(kParameterTable<Real>[k], image + regs::kHoldingPlcCount + 1 + 2 * k,
                            params)) {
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
