#pragma once
// Input registers: the PLC's status block (0-13) and the unit's health block (100-117),
// read from the tick's snapshot (docs/plc.md).
#include <cstdint>

#include "firmware/unit/plc/register_access.hpp"
#include "firmware/unit/plc/register_codec.hpp"

namespace servopneu::fw::unit {

namespace detail {
constexpr std::uint16_t saturate_u16(double v) {
  if (!(v > 0.0)) return 0;
  return v >= 65535.0 ? 65535 : static_cast<std::uint16_t>(v);
}

}  // namespace detail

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
