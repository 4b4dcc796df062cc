#pragma once
// Modbus PDU (function code + data) <-> RegisterRequest. Pure functions, no libmodbus:
// the server, the tests and the fuzz target share them. Function codes served: 03 read
// holding, 04 read input, 06 write single, 16 write multiple; anything else gets 01.
#include <cstddef>
#include <cstdint>

#include "io/modbus/register_request.hpp"

namespace servopneu::io::modbus {

inline constexpr std::uint8_t kReadHolding = 0x03;
inline constexpr std::uint8_t kReadInput = 0x04;
inline constexpr std::uint8_t kWriteSingle = 0x06;
inline constexpr std::uint8_t kWriteMultiple = 0x10;

// Parses `pdu` (function code first). Returns none and fills `out`, or the exception the
// request deserves (01 unknown function, 03 malformed length or quantity).
ModbusException parse_pdu(const std::uint8_t* pdu, std::size_t size, RegisterRequest& out);

}  // namespace servopneu::io::modbus
