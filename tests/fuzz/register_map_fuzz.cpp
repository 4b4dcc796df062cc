// libFuzzer target: arbitrary Modbus PDUs through the PDU parser and the register map of
// a running unit (ticked between requests on the test bench's fake axis).
// Input: a sequence of [length byte][PDU bytes]. Oracles, each a crash when violated:
//   - only exceptions 01, 02, 03 or success come back;
//   - a refused write changes no register; an accepted one reads back as written
//     (register 100 reads a status, and "factory defaults" rewrites the parameters);
//   - the valve never gets a non-finite command, and outside the controlled states it
//     gets the safe command.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "io/modbus/pdu.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

using namespace servopneu::fw::unit;
using servopneu::io::modbus::execute;
using servopneu::io::modbus::parse_pdu;
using servopneu::io::modbus::RegisterRequest;
using servopneu::io::modbus::RequestKind;
using Unit = PositioningUnit<float>;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// Every holding register, in address order (0-16, 100, 110..).
std::vector<std::uint16_t> holding_image(Unit& unit) {
  std::vector<std::uint16_t> image;
  std::uint16_t r[125];
  check(read_holding(unit, 0, 17, r) == ModbusException::none);
  image.insert(image.end(), r, r + 17);
  check(read_holding(unit, 100, 1, r) == ModbusException::none);
  image.push_back(r[0]);
  for (std::uint32_t a = regs::kHoldingParamBase; a < kHoldingParamEnd<float>; a += 100) {
    const auto n =
        static_cast<std::uint16_t>(std::min<std::uint32_t>(100, kHoldingParamEnd<float> - a));
    check(read_holding(unit, static_cast<std::uint16_t>(a), n, r) == ModbusException::none);
    image.insert(image.end(), r, r + n);
  }
  return image;
}

std::size_t image_index(std::uint32_t addr) {
  if (addr < 17) return addr;
  if (addr == 100) return 17;
  return 18 + (addr - regs::kHoldingParamBase);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  servopneu::test::UnitBench<> bench;  // PID law, toy plant
  Unit unit;                           // the default unit (LawBank)
  servopneu::test::FakeAxis& axis = bench.axis;
  std::size_t pos = 0;
  for (int ticks = 0; ticks < 5; ++ticks) {
    unit.tick(axis);
    axis.advance();
  }
  while (pos < size) {
    const std::size_t len = data[pos++];
    const std::size_t n = std::min(len, size - pos);
    RegisterRequest request;
    const ModbusException parsed = parse_pdu(data + pos, n, request);
    pos += n;
    if (parsed == ModbusException::none) {
      const bool write = request.kind == RequestKind::write_holding;
      const std::vector<std::uint16_t> before =
          write ? holding_image(unit) : std::vector<std::uint16_t>{};
      const auto reply = execute(unit, request);
      const auto e = reply.exception;
      check(e == ModbusException::none || e == ModbusException::illegal_data_address ||
            e == ModbusException::illegal_data_value);
      if (write) {
        const std::vector<std::uint16_t> after = holding_image(unit);
        if (e != ModbusException::none) {
          check(before == after);
        } else {
          bool defaults = false;
          for (std::uint32_t i = 0; i < request.count; ++i) {
            const std::uint32_t addr = request.address + i;
            if (addr == 100) {
              defaults |= request.values[i] == 3;
              continue;
            }
            check(after[image_index(addr)] == request.values[i]);
          }
          if (!defaults) {
            for (std::size_t k = 0; k < before.size(); ++k) {
              const bool written = k >= image_index(request.address) &&
                                   k < image_index(request.address) + request.count;
              if (!written && k != 17) check(before[k] == after[k]);
            }
          }
        }
      }
    } else {
      check(parsed == ModbusException::illegal_function ||
            parsed == ModbusException::illegal_data_value);
    }
    unit.tick(axis);
    axis.advance();
    const auto& s = unit.snapshot();
    check(std::isfinite(s.u));
    const bool controlled = s.state == DriveState::operation_enabled ||
                            s.state == DriveState::quick_stop_active ||
                            s.state == DriveState::fault_reaction_active;
    if (!controlled) check(s.u == unit.parameters().unit.safe_valve_command);
  }
  return 0;
}
