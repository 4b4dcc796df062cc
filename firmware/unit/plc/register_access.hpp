#pragma once
// What every register access shares: the Modbus exception codes, who sent a request, the
// persistence command of holding 100, the fixed addresses and the unit interface the map
// needs. The map itself: register_map.hpp (holding), input_registers.hpp (input).
#include <concepts>
#include <cstdint>

#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "firmware/unit/unit_snapshot.hpp"

namespace servopneu::fw::unit {

enum class ModbusException : std::uint8_t {
  none = 0,
  illegal_function = 1,
  illegal_data_address = 2,
  illegal_data_value = 3,
  server_device_failure = 4,
  server_device_busy = 6,
};

// Who sent a request, which decides what it may change and whether it proves the PLC alive
// (docs/plc.md "Who may write what").
enum class RequestOrigin : std::uint8_t {
  plc,            // an addressed Modbus request (TCP, or RTU to this unit id)
  plc_broadcast,  // RTU unit id 0: nobody answers it, so it may not change parameters
  local_page,     // the operating window: never feeds the PLC's communication watchdog
};

// Only the PLC's own requests show the PLC is alive; a page polling the unit must not
// hide a dead PLC from the watchdog.
constexpr bool feeds_watchdog(RequestOrigin origin) {
  return origin != RequestOrigin::local_page;
}

// Holding 100: persistence commands, and their state when read back.
enum class ParameterCommand : std::uint16_t { none = 0, save = 1, load = 2, factory_defaults = 3 };
namespace param_status {
inline constexpr std::uint16_t idle_ok = 0;
inline constexpr std::uint16_t pending = 0x0100;  // | command
inline constexpr std::uint16_t failed = 0x0200;   // | command
}  // namespace param_status

namespace regs {
inline constexpr std::uint16_t kHoldingPlcCount = 18;  // 0..17
inline constexpr std::uint16_t kHoldingParamCommand = 100;
inline constexpr std::uint16_t kMaxReadCount = 125;  // Modbus limits per request
inline constexpr std::uint16_t kMaxWriteCount = 123;
}  // namespace regs

// What the map needs of a unit (PositioningUnit provides it; tests may use a smaller one).
template <typename U>
concept RegisterUnit = requires(U u, const U cu, const PlcObjects& plc,
                                const UnitParameters<typename U::real_type>& params,
                                ParameterCommand command) {
  { cu.plc() } -> std::convertible_to<const PlcObjects&>;
  { cu.parameters() } -> std::convertible_to<const UnitParameters<typename U::real_type>&>;
  { cu.snapshot() } -> std::convertible_to<const UnitSnapshot<typename U::real_type>&>;
  { cu.parameters_writable() } -> std::convertible_to<bool>;
  { cu.parameter_command_status() } -> std::convertible_to<std::uint16_t>;
  u.set_plc(plc);
  { u.set_parameters(params) } -> std::convertible_to<bool>;
  u.request_parameter_command(command);
  u.note_valid_request();
};

}  // namespace servopneu::fw::unit
