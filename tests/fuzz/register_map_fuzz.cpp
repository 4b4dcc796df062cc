// libFuzzer target: arbitrary Modbus PDUs through the PDU parser and the register map of
// a running unit (ticked between requests on the test bench's fake axis).
// Input: a sequence of [length byte][PDU bytes]. Oracles, each a crash when violated:
//   - every reply carries exactly the exception the Modbus application protocol asks for
//     (V1.1b3, 6.3/6.4/6.6/6.12: unknown function 01; quantity 03, checked first, at most
//     125 registers read and 123 written; then an unmapped address 02; then the values);
//   - a value refusal (03) is about the values: the same request rewriting the registers'
//     present contents is accepted whenever parameters may be written at all;
//   - a refused write changes no register; an accepted one reads back as written
//     (register 100 reads a status, and "factory defaults" rewrites the parameters);
//   - the valve never gets a non-finite command, and outside the controlled states it
//     gets the safe command.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/unit/plc/input_registers.hpp"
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

// The parameter object whose two registers include `addr`, or -1: a linear walk of the
// dictionary's addresses, not the map's own lookup.
int parameter_of(std::uint32_t addr) {
  for (std::size_t k = 0; k < kParameterCount<float>; ++k) {
    const std::uint32_t first = kParameterTable<float>[k].address;
    if (addr >= first && addr < first + 2) return static_cast<int>(k);
  }
  return -1;
}

// One past the last parameter object.
constexpr std::uint32_t kParamEnd = kParameterTable<float>.back().address + 2u;

// The PLC objects' holding registers 0-17 (docs/plc.md), written out.
constexpr std::uint32_t kPlcCount = 18;

// Every holding register, in address order (0-17, 100, then each parameter object).
std::vector<std::uint16_t> holding_image(Unit& unit) {
  std::vector<std::uint16_t> image;
  std::uint16_t r[125];
  check(read_holding(unit, 0, kPlcCount, r) == ModbusException::none);
  image.insert(image.end(), r, r + kPlcCount);
  check(read_holding(unit, 100, 1, r) == ModbusException::none);
  image.push_back(r[0]);
  for (const auto& d : kParameterTable<float>) {
    check(read_holding(unit, d.address, 2, r) == ModbusException::none);
    image.insert(image.end(), r, r + 2);
  }
  return image;
}

// Writing smc.configuration writes its preset into the other smc.* rows (documented on the
// object, firmware/control/smc_objects.hpp): a write that covers it may change them.
bool writes_smc_preset(const RegisterRequest& request) {
  const auto* preset = parameter_named<float>("smc.configuration");
  return preset != nullptr && request.address <= preset->address + 1u &&
         request.address + request.count > preset->address;
}
bool is_smc_row(std::size_t image_k) {
  if (image_k <= kPlcCount) return false;
  const std::string_view name = kParameterTable<float>[(image_k - kPlcCount - 1) / 2].name;
  return name.starts_with("smc.");
}

std::size_t image_index(std::uint32_t addr) {
  if (addr < kPlcCount) return addr;
  if (addr == 100) return kPlcCount;
  const int k = parameter_of(addr);
  return kPlcCount + 1 + 2 * static_cast<std::size_t>(k) +
         (addr - kParameterTable<float>[k].address);
}

// The Modbus limits per request (V1.1b3 6.3, 6.4, 6.12), written out rather than taken
// from the code under test.
constexpr std::uint32_t kMaxRead = 125;
constexpr std::uint32_t kMaxWrite = 123;

// The documented maps (docs/plc.md): holding 0-17, 100 and two per parameter object;
// input: the registers of the input objects (walked from their tables, not the map's own
// per-block ranges), one block per request.
bool holding_mapped(std::uint32_t addr, std::uint32_t count) {
  for (std::uint32_t a = addr; a < addr + count; ++a) {
    const bool mapped = a < kPlcCount || a == 100 || parameter_of(a) >= 0;
    if (!mapped) return false;
  }
  return true;
}

// Whether an input object covers register `addr`: the objects' registers, marked once
// (a request asks for up to 125 registers, each would otherwise walk every object).
bool input_object_at(std::uint32_t addr) {
  static const std::vector<bool> covered = [] {
    std::vector<bool> marks(1u << 16, false);
    detail::for_each_input_object<float>([&](const servopneu::fw::dictionary::ObjectInfo& o) {
      for (std::uint32_t i = 0; i < servopneu::fw::dictionary::register_count(o.type); ++i)
        marks[std::uint32_t{o.address} + i] = true;
    });
    return marks;
  }();
  return addr < covered.size() && covered[addr];
}

bool input_mapped(std::uint32_t addr, std::uint32_t count) {
  namespace dictionary = servopneu::fw::dictionary;
  const dictionary::AddressBlock* block = dictionary::block_of(dictionary::kInputBlocks, addr);
  for (std::uint32_t a = addr; a < addr + count; ++a) {
    if (!input_object_at(a) || dictionary::block_of(dictionary::kInputBlocks, a) != block)
      return false;
  }
  return true;
}

std::uint16_t be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

// What parse_pdu must answer for these bytes.
ModbusException expected_parse(const std::uint8_t* pdu, std::size_t n) {
  if (n < 1) return ModbusException::illegal_function;
  const std::uint8_t f = pdu[0];
  if (f != 0x03 && f != 0x04 && f != 0x06 && f != 0x10) return ModbusException::illegal_function;
  if (n < 5) return ModbusException::illegal_data_value;
  const std::uint32_t count = be16(pdu + 3);
  if (f == 0x03 || f == 0x04) {
    return count >= 1 && count <= kMaxRead ? ModbusException::none
                                           : ModbusException::illegal_data_value;
  }
  if (f == 0x06) return ModbusException::none;
  if (n < 6 || count < 1 || count > kMaxWrite || pdu[5] != 2 * count || n < 6 + 2 * count) {
    return ModbusException::illegal_data_value;
  }
  return ModbusException::none;
}

// The exception a request must get before any value is looked at (none: values decide).
ModbusException expected_before_values(const RegisterRequest& r) {
  const bool write = r.kind == RequestKind::write_holding;
  if (r.count < 1 || r.count > (write ? kMaxWrite : kMaxRead)) {
    return ModbusException::illegal_data_value;
  }
  const bool mapped = r.kind == RequestKind::read_input ? input_mapped(r.address, r.count)
                                                        : holding_mapped(r.address, r.count);
  return mapped ? ModbusException::none : ModbusException::illegal_data_address;
}

// The write `r` with the values replaced by what the registers hold now (register 100:
// "no command"), run on a copy of the unit so that the fuzzed one is not disturbed.
ModbusException rewrite_present_values(const Unit& unit, const RegisterRequest& r,
                                       const std::vector<std::uint16_t>& image) {
  Unit copy = unit;
  RegisterRequest same = r;
  for (std::uint32_t i = 0; i < r.count; ++i) {
    const std::uint32_t addr = r.address + i;
    same.values[i] = addr == 100 ? 0 : image[image_index(addr)];
  }
  return execute(copy, same).exception;
}

// One request through the parser and the map, every oracle checked, then one tick.
void exercise(Unit& unit, servopneu::test::FakeAxis& axis, const std::uint8_t* pdu, std::size_t n) {
  RegisterRequest request;
  const ModbusException parsed = parse_pdu(pdu, n, request);
  check(parsed == expected_parse(pdu, n));
  if (parsed == ModbusException::none) {
    const bool write = request.kind == RequestKind::write_holding;
    const std::vector<std::uint16_t> before =
        write ? holding_image(unit) : std::vector<std::uint16_t>{};
    const ModbusException structural = expected_before_values(request);
    bool touches_parameters = false;
    for (std::uint32_t i = 0; write && i < request.count; ++i)
      touches_parameters |= request.address + i >= 100;
    const ModbusException present_values = write && structural == ModbusException::none
                                               ? rewrite_present_values(unit, request, before)
                                               : ModbusException::none;
    const bool writable = unit.parameters_writable();
    const auto reply = execute(unit, request);
    const auto e = reply.exception;
    if (structural != ModbusException::none || !write) {
      check(e == structural);  // reads have no values to refuse
    } else if (touches_parameters && !writable) {
      check(e == ModbusException::illegal_data_value);
      check(present_values == ModbusException::illegal_data_value);
    } else {
      check(present_values == ModbusException::none);
      check(e == ModbusException::none || e == ModbusException::illegal_data_value);
    }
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
            const bool preset_row = writes_smc_preset(request) && is_smc_row(k);
            if (!written && k != kPlcCount && !preset_row) check(before[k] == after[k]);
          }
        }
      }
    }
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

// Requests at the edges of the quantity limits and of the maps, once per process: the
// fuzzer need not stumble on a 246-byte write of exactly 123 registers by itself.
void exercise_limits() {
  servopneu::test::FakeAxis axis;
  Unit unit;
  const auto request = [&](std::uint8_t function, std::uint32_t addr, std::uint32_t count) {
    std::vector<std::uint8_t> pdu{
        function, static_cast<std::uint8_t>(addr >> 8), static_cast<std::uint8_t>(addr),
        static_cast<std::uint8_t>(count >> 8), static_cast<std::uint8_t>(count)};
    if (function == 0x10) {
      pdu.push_back(static_cast<std::uint8_t>(2 * count));
      pdu.resize(pdu.size() + 2 * count, 0);
    }
    exercise(unit, axis, pdu.data(), pdu.size());
  };
  const std::uint32_t end = kParamEnd;
  const std::uint32_t base = kParameterTable<float>[0].address;
  for (const std::uint32_t count : {kMaxWrite - 1, kMaxWrite, kMaxWrite + 1}) {
    request(0x10, base, count);
    request(0x10, end - count, count);
  }
  for (const std::uint32_t count : {kMaxRead - 1, kMaxRead, kMaxRead + 1}) {
    request(0x03, base, count);
    request(0x03, end - count, count);
  }
  for (const std::uint32_t count : {1u, 17u, 18u, 19u}) request(0x10, 0, count);
  // Each input block read to the last register its objects use, and one further.
  for (const auto* block : servopneu::fw::dictionary::kInputBlocks) {
    std::uint32_t used = block->first;
    while (input_object_at(used)) ++used;
    const std::uint32_t count = used - block->first;
    for (const std::uint32_t n : {count - 1, count, count + 1}) request(0x04, block->first, n);
    request(0x04, used - 2, 2);
    request(0x04, used - 1, 2);
  }
  request(0x03, end - 1, 2);
  request(0x06, end, 0);
  request(0x06, 18, 0);
  request(0x06, base - 1, 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool limits_checked = (exercise_limits(), true);
  (void)limits_checked;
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
    exercise(unit, axis, data + pos, n);
    pos += n;
  }
  return 0;
}
