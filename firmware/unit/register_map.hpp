#pragma once
// The Modbus register map of plc-interface.md (holding 0-16, input 0-13) and the
// project's extensions (holding 100 and 110.., input 100..; docs/plc.md), as pure
// functions over a unit. Both the Modbus server and the operating window call these, so
// the range checks exist once. Every function returns a Modbus exception code; a write is
// all or nothing: it is decoded into copies, checked as a whole, then committed.
//
// Check order follows the Modbus application protocol (V1.1b3, 6.3/6.4/6.12): quantity
// (03), then address range (02), then values (03).
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "firmware/unit/parameter_registers.hpp"
#include "firmware/unit/plc_objects.hpp"
#include "firmware/unit/register_codec.hpp"
#include "firmware/unit/unit_parameters.hpp"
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
inline constexpr std::uint16_t kHoldingPlcCount = 17;  // 0..16
inline constexpr std::uint16_t kHoldingParamCommand = 100;
inline constexpr std::uint16_t kHoldingParamBase = 110;
inline constexpr std::uint16_t kInputPlcCount = 14;  // 0..13
inline constexpr std::uint16_t kInputExtBase = 100;
inline constexpr std::uint16_t kInputExtCount = 18;  // 100..117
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

inline void encode_plc(const PlcObjects& p, std::uint16_t* r) {
  r[0] = p.controlword;
  r[1] = static_cast<std::uint16_t>(p.mode_of_operation);
  put_i32(r + 2, p.target_position_nm);
  put_u32(r + 4, p.profile_velocity_um_s);
  put_u32(r + 6, p.profile_acceleration_um_s2);
  put_u32(r + 8, p.profile_deceleration_um_s2);
  put_u32(r + 10, p.position_window_nm);
  r[12] = p.position_window_time_ms;
  put_u32(r + 13, p.following_error_window_nm);
  r[15] = p.following_error_timeout_ms;
  r[16] = p.watchdog_ms;
}

inline bool decode_plc(const std::uint16_t* r, PlcObjects& p) {
  p.controlword = r[0];
  p.mode_of_operation = static_cast<std::int16_t>(r[1]);
  p.target_position_nm = get_i32(r + 2);
  p.profile_velocity_um_s = get_u32(r + 4);
  p.profile_acceleration_um_s2 = get_u32(r + 6);
  p.profile_deceleration_um_s2 = get_u32(r + 8);
  p.position_window_nm = get_u32(r + 10);
  p.position_window_time_ms = r[12];
  p.following_error_window_nm = get_u32(r + 13);
  p.following_error_timeout_ms = r[15];
  p.watchdog_ms = r[16];
  // Profile values above int32 would overflow the unit's signed arithmetic.
  constexpr std::uint32_t kMax = 0x7FFFFFFFu;
  return p.mode_of_operation == kModeProfilePosition && p.profile_velocity_um_s <= kMax &&
         p.profile_acceleration_um_s2 <= kMax && p.profile_deceleration_um_s2 <= kMax &&
         p.position_window_nm <= kMax && p.following_error_window_nm <= kMax;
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

constexpr std::uint16_t saturate_u16(double v) {
  if (!(v > 0.0)) return 0;
  return v >= 65535.0 ? 65535 : static_cast<std::uint16_t>(v);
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

template <RegisterUnit Unit>
ModbusException read_input(Unit& unit, std::uint16_t addr, std::uint16_t count, std::uint16_t* out,
                           RequestOrigin origin = RequestOrigin::plc) {
  using Real = typename Unit::real_type;
  if (count == 0 || count > regs::kMaxReadCount) return ModbusException::illegal_data_value;
  const std::uint32_t end = std::uint32_t{addr} + count;
  const bool in_plc = end <= regs::kInputPlcCount;
  const bool in_ext =
      addr >= regs::kInputExtBase && end <= regs::kInputExtBase + regs::kInputExtCount;
  if (!in_plc && !in_ext) return ModbusException::illegal_data_address;
  const UnitSnapshot<Real>& s = unit.snapshot();
  std::uint16_t image[regs::kInputExtCount] = {};
  std::uint32_t base = 0;
  if (in_plc) {
    image[0] = s.statusword;
    image[1] = static_cast<std::uint16_t>(unit.plc().mode_of_operation);
    put_i32(image + 2, s.position_nm);
    put_i32(image + 4, s.velocity_um_s);
    put_i32(image + 6, s.following_error_nm);
    image[8] = static_cast<std::uint16_t>(s.error_code);
    image[9] = s.has_pressures ? detail::saturate_u16(static_cast<double>(s.pa_pa) / 100.0) : 0;
    image[10] = s.has_pressures ? detail::saturate_u16(static_cast<double>(s.pb_pa) / 100.0) : 0;
    image[11] = static_cast<std::uint16_t>(s.valve_mv);
    put_u32(image + 12, s.cycle);
  } else {
    base = regs::kInputExtBase;
    const TickTiming& t = s.timing;
    put_u32(image + 0, t.last_period_us);
    put_u32(image + 2, t.min_period_us);
    put_u32(image + 4, t.max_period_us);
    put_u32(image + 6, t.max_abs_jitter_us);
    put_u32(image + 8, t.missed_deadlines);
    put_u32(image + 10, t.last_exec_us);
    put_u32(image + 12, t.max_exec_us);
    image[14] = kParameterLayoutVersion;
    image[15] = static_cast<std::uint16_t>(kParameterCount<Real>);
    put_i32(image + 16, s.target_nm);
  }
  for (std::uint32_t i = 0; i < count; ++i) out[i] = image[addr - base + i];
  if (feeds_watchdog(origin)) unit.note_valid_request();
  return ModbusException::none;
}

}  // namespace servopneu::fw::unit
