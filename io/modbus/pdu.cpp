#include "io/modbus/pdu.hpp"

namespace servopneu::io::modbus {
namespace {
std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
}  // namespace

ModbusException parse_pdu(const std::uint8_t* pdu, std::size_t size, RegisterRequest& out) {
  if (size < 1) return ModbusException::illegal_function;
  const std::uint8_t function = pdu[0];
  if (function != kReadHolding && function != kReadInput && function != kWriteSingle &&
      function != kWriteMultiple) {
    return ModbusException::illegal_function;
  }
  if (size < 5) return ModbusException::illegal_data_value;
  out.address = be16(pdu + 1);
  switch (function) {
    case kReadHolding:
    case kReadInput:
      out.kind = function == kReadHolding ? RequestKind::read_holding : RequestKind::read_input;
      out.count = be16(pdu + 3);
      if (out.count < 1 || out.count > fw::unit::regs::kMaxReadCount) {
        return ModbusException::illegal_data_value;
      }
      return ModbusException::none;
    case kWriteSingle:
      out.kind = RequestKind::write_holding;
      out.count = 1;
      out.values[0] = be16(pdu + 3);
      return ModbusException::none;
    default: {  // write multiple
      out.kind = RequestKind::write_holding;
      out.count = be16(pdu + 3);
      if (size < 6 || out.count < 1 || out.count > fw::unit::regs::kMaxWriteCount) {
        return ModbusException::illegal_data_value;
      }
      const std::size_t bytes = pdu[5];
      if (bytes != 2u * out.count || size < 6 + bytes) return ModbusException::illegal_data_value;
      for (std::size_t i = 0; i < out.count; ++i) out.values[i] = be16(pdu + 6 + 2 * i);
      return ModbusException::none;
    }
  }
}

}  // namespace servopneu::io::modbus
