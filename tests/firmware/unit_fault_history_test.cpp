// The fault history: latched faults with their tick and time, newest first, over Modbus
// (input fault_history block), kept through a fault reset, and a ring that wraps.
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/dictionary/address_blocks.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

using servopneu::fw::unit::ErrorCode;
using servopneu::fw::unit::FaultHistory;
using servopneu::fw::unit::kFaultEntriesOffset;
using servopneu::fw::unit::kFaultEntryRegisters;
using servopneu::fw::unit::ModbusException;
using servopneu::test::UnitBench;
namespace sw = servopneu::fw::unit::sw;

constexpr std::uint16_t kBase = servopneu::fw::dictionary::input::kFaultHistory.first;

struct Entry {
  std::uint16_t code;
  std::uint32_t cycle;
  std::uint32_t time_ms;
};

struct History {
  std::uint32_t count = 0;
  Entry entry[FaultHistory::kCapacity]{};
};

std::uint32_t u32(const std::uint16_t* r) {
  return (std::uint32_t{r[0]} << 16) | r[1];
}

// Reads the whole block as a PLC would, in one request.
template <typename Bench>
History read_history(Bench& b) {
  constexpr std::uint16_t kCount =
      kFaultEntriesOffset + FaultHistory::kCapacity * kFaultEntryRegisters;
  std::uint16_t r[kCount] = {};
  EXPECT_EQ(servopneu::fw::unit::read_input(b.unit, kBase, kCount, r), ModbusException::none);
  History h;
  h.count = u32(r);
  for (std::size_t k = 0; k < FaultHistory::kCapacity; ++k) {
    const std::uint16_t* e = r + kFaultEntriesOffset + k * kFaultEntryRegisters;
    h.entry[k] = {e[0], u32(e + 1), u32(e + 3)};
  }
  return h;
}

// A sensor fault (one illegal quadrature transition) from Operation enabled; returns the
// tick it was latched in.
template <typename Bench>
std::uint32_t sensor_fault(Bench& b) {
  EXPECT_TRUE(b.enable());
  b.axis.illegal_transitions += 1;
  b.tick();
  EXPECT_TRUE(b.status(sw::fault));
  return b.unit.snapshot().cycle;
}

template <typename Bench>
void fault_reset(Bench& b) {
  b.controlword(0x00);
  b.controlword(0x80);
  b.controlword(0x00);
  EXPECT_FALSE(b.status(sw::fault));
}

TEST(FaultHistory, TwoDifferentFaultsReadNewestFirstWithTickAndTime) {
  UnitBench<> b;
  b.run_ms(20);
  History h = read_history(b);
  EXPECT_EQ(h.count, 0u);
  EXPECT_EQ(h.entry[0].code, 0u);

  const std::uint32_t first = sensor_fault(b);
  fault_reset(b);
  // Second fault: the PLC arms a 20 ms watchdog and falls silent.
  ASSERT_TRUE(b.enable());
  ASSERT_EQ(b.write(16, {20}), ModbusException::none);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::fault); }, 500));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::communication_watchdog);

  h = read_history(b);
  EXPECT_EQ(h.count, 2u);
  EXPECT_EQ(h.entry[0].code, 0x8130);
  EXPECT_EQ(h.entry[1].code, 0x7305);
  EXPECT_EQ(h.entry[1].cycle, first);
  EXPECT_GT(h.entry[0].cycle, first);
  EXPECT_EQ(h.entry[2].code, 0u);  // not yet filled
  // The bench's clock starts at 0 and steps 2 ms per tick, the first tick being cycle 1.
  for (int k = 0; k < 2; ++k) EXPECT_EQ(h.entry[k].time_ms, (h.entry[k].cycle - 1) * 2) << k;
}

TEST(FaultHistory, FaultResetClearsTheErrorCodeButNotTheHistory) {
  UnitBench<> b;
  const std::uint32_t cycle = sensor_fault(b);
  fault_reset(b);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::none);
  std::uint16_t error_code = 1;
  ASSERT_EQ(servopneu::fw::unit::read_input(b.unit, 8, 1, &error_code), ModbusException::none);
  EXPECT_EQ(error_code, 0u);
  const History h = read_history(b);
  EXPECT_EQ(h.count, 1u);
  EXPECT_EQ(h.entry[0].code, 0x7305);
  EXPECT_EQ(h.entry[0].cycle, cycle);
}

TEST(FaultHistory, TheRingKeepsTheNewestAndCountsAll) {
  UnitBench<> b;
  constexpr std::size_t kFaults = FaultHistory::kCapacity + 4;
  std::uint32_t cycles[kFaults] = {};
  for (std::size_t i = 0; i < kFaults; ++i) {
    cycles[i] = sensor_fault(b);
    fault_reset(b);
  }
  const History h = read_history(b);
  EXPECT_EQ(h.count, kFaults);
  for (std::size_t k = 0; k < FaultHistory::kCapacity; ++k) {
    EXPECT_EQ(h.entry[k].cycle, cycles[kFaults - 1 - k]) << "entry " << k;
    EXPECT_EQ(h.entry[k].code, 0x7305) << "entry " << k;
  }
}

TEST(FaultHistory, TheRingAlone) {
  FaultHistory h;
  EXPECT_EQ(h.size(), 0u);
  EXPECT_EQ(h.newest(0).code, ErrorCode::none);
  for (std::uint32_t i = 1; i <= 40; ++i) h.record(ErrorCode::following_error, i, 10 * i);
  EXPECT_EQ(h.count(), 40u);
  EXPECT_EQ(h.size(), FaultHistory::kCapacity);
  EXPECT_EQ(h.newest(0).cycle, 40u);
  EXPECT_EQ(h.newest(0).time_ms, 400u);
  EXPECT_EQ(h.newest(FaultHistory::kCapacity - 1).cycle, 40u - FaultHistory::kCapacity + 1);
  EXPECT_EQ(h.newest(FaultHistory::kCapacity).cycle, 0u);  // beyond the ring: empty
}

}  // namespace
