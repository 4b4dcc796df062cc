#pragma once
// One Modbus request PDU (function code and data) served from the unit's register map
// (firmware/unit/plc/register_map.hpp, input_registers.hpp), the reply PDU written out:
// 03 read holding, 04 read input, 06 write single, 16 write multiple; any other function
// gets exception 01. The map's own checks decide 02 and 03; a PDU whose length does not
// fit its function gets 03 (V1.1b3, 7: "illegal data value ... structure of the request").
// The same map serves libmodbus on the host (io/modbus), so both links answer alike.
#include <cstddef>
#include <cstdint>

#include "firmware/unit/plc/input_registers.hpp"
#include "firmware/unit/plc/register_map.hpp"

namespace servopneu::fw::link {

using unit::ModbusException;
using unit::RequestOrigin;

inline constexpr std::uint8_t kReadHolding = 0x03;
inline constexpr std::uint8_t kReadInput = 0x04;
inline constexpr std::uint8_t kWriteSingle = 0x06;
inline constexpr std::uint8_t kWriteMultiple = 0x10;
inline constexpr std::size_t kMaxPdu = 253;

namespace detail {
constexpr std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
constexpr void put_be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
constexpr std::size_t exception_reply(std::uint8_t function, ModbusException e, std::uint8_t* out) {
  out[0] = static_cast<std::uint8_t>(function | 0x80u);
  out[1] = static_cast<std::uint8_t>(e);
  return 2;
}
}  // namespace detail

// Serves `pdu` (function code first) and writes the reply PDU to `out` (kMaxPdu bytes);
// returns its length. `exception` tells what the reply is (none: a normal reply).
template <typename Unit>
std::size_t serve_pdu(Unit& unit, const std::uint8_t* pdu, std::size_t size, std::uint8_t* out,
                      RequestOrigin origin, ModbusException& exception) {
  using detail::be16;
  exception = ModbusException::none;
  const std::uint8_t function = size > 0 ? pdu[0] : 0;
  auto fail = [&](ModbusException e) {
    exception = e;
    return detail::exception_reply(function, e, out);
  };
  if (function != kReadHolding && function != kReadInput && function != kWriteSingle &&
      function != kWriteMultiple) {
    return fail(ModbusException::illegal_function);
  }
  if (size < 5) return fail(ModbusException::illegal_data_value);
  const std::uint16_t address = be16(pdu + 1);
  switch (function) {
    case kReadHolding:
    case kReadInput: {
      if (size != 5) return fail(ModbusException::illegal_data_value);
      const std::uint16_t count = be16(pdu + 3);
      std::uint16_t values[unit::regs::kMaxReadCount];
      // The map checks the count first (03) and never writes beyond it.
      const ModbusException e =
          count > unit::regs::kMaxReadCount ? ModbusException::illegal_data_value
          : function == kReadHolding ? unit::read_holding(unit, address, count, values, origin)
                                     : unit::read_input(unit, address, count, values, origin);
      if (e != ModbusException::none) return fail(e);
      out[0] = function;
      out[1] = static_cast<std::uint8_t>(2 * count);
      for (std::size_t i = 0; i < count; ++i) detail::put_be16(out + 2 + 2 * i, values[i]);
      return 2 + 2 * std::size_t{count};
    }
    case kWriteSingle: {
      if (size != 5) return fail(ModbusException::illegal_data_value);
      const std::uint16_t value = be16(pdu + 3);
      const ModbusException e = unit::write_holding(unit, address, 1, &value, origin);
      if (e != ModbusException::none) return fail(e);
      for (std::size_t i = 0; i < 5; ++i) out[i] = pdu[i];  // the echo of the request
      return 5;
    }
    default: {  // write multiple
      if (size < 6) return fail(ModbusException::illegal_data_value);
      const std::uint16_t count = be16(pdu + 3);
      const std::size_t bytes = pdu[5];
      if (count < 1 || count > unit::regs::kMaxWriteCount || bytes != 2u * count ||
          size != 6 + bytes) {
        return fail(ModbusException::illegal_data_value);
      }
      std::uint16_t values[unit::regs::kMaxWriteCount];
      for (std::size_t i = 0; i < count; ++i) values[i] = be16(pdu + 6 + 2 * i);
      const ModbusException e = unit::write_holding(unit, address, count, values, origin);
      if (e != ModbusException::none) return fail(e);
      for (std::size_t i = 0; i < 5; ++i) out[i] = pdu[i];  // function, address, quantity
      return 5;
    }
  }
}

}  // namespace servopneu::fw::link
