#pragma once
// One register transaction between a network thread and the control tick, in plain
// fixed-size form so that it crosses the mailbox without allocation.
#include <array>
#include <cstdint>

#include "firmware/unit/plc/register_map.hpp"

namespace servopneu::io::modbus {

using fw::unit::ModbusException;
using fw::unit::RequestOrigin;

enum class RequestKind : std::uint8_t { read_holding, read_input, write_holding };

inline constexpr std::uint16_t kMaxRegisters = fw::unit::regs::kMaxReadCount;

struct RegisterRequest {
  RequestKind kind = RequestKind::read_holding;
  std::uint16_t address = 0;
  std::uint16_t count = 0;
  RequestOrigin origin = RequestOrigin::plc;  // what it may change, whether it feeds the watchdog
  std::array<std::uint16_t, kMaxRegisters> values{};  // write data
};

struct RegisterReply {
  ModbusException exception = ModbusException::none;
  std::array<std::uint16_t, kMaxRegisters> values{};  // read data
};

// Runs one request against a unit through the register map (tick side).
template <fw::unit::RegisterUnit Unit>
RegisterReply execute(Unit& unit, const RegisterRequest& request) {
  RegisterReply reply;
  switch (request.kind) {
    case RequestKind::read_holding:
      reply.exception = fw::unit::read_holding(unit, request.address, request.count,
                                               reply.values.data(), request.origin);
      break;
    case RequestKind::read_input:
      reply.exception = fw::unit::read_input(unit, request.address, request.count,
                                             reply.values.data(), request.origin);
      break;
    case RequestKind::write_holding:
      reply.exception = fw::unit::write_holding(unit, request.address, request.count,
                                                request.values.data(), request.origin);
      break;
  }
  return reply;
}

}  // namespace servopneu::io::modbus
