// The unit's own Modbus RTU slave (firmware/link): CRC-16, framing by silence, functions
// 03/04/06/16 on the register map, exceptions 01/02/03, broadcast, its own address.
// Expected frames are golden bytes (CRCs computed independently of firmware/link, the
// published 01 03 00 00 00 0A C5 CD and 01 05 00 00 FF 00 8C 3A among them).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "firmware/link/crc16.hpp"
#include "firmware/link/modbus_rtu_slave.hpp"
#include "firmware/unit/positioning_unit.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace fw = servopneu::fw;
namespace link = servopneu::fw::link;
using Bytes = std::vector<std::uint8_t>;
using Unit = fw::unit::PositioningUnit<float>;

TEST(RtuCrc16, PublishedCheckValues) {
  const Bytes check{'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(link::crc16_modbus(check.data(), check.size()), 0x4B37);  // CRC-16/MODBUS check
  const Bytes read{0x01, 0x03, 0x00, 0x00, 0x00, 0x0A};
  EXPECT_EQ(link::crc16_modbus(read.data(), read.size()), 0xCDC5);  // sent C5 CD
  // Continued over two parts, the same CRC.
  EXPECT_EQ(link::crc16_modbus(read.data() + 2, 4, link::crc16_modbus(read.data(), 2)), 0xCDC5);
}

TEST(RtuTiming, CharacterTimesAndTheFixedValuesAbove19200Baud) {
  // 11 bits at 19200 baud: 573 us per character.
  EXPECT_EQ(link::rtu_timing(19200).t1_5_us, 860u);
  EXPECT_EQ(link::rtu_timing(19200).t3_5_us, 2006u);
  EXPECT_EQ(link::rtu_timing(9600).t3_5_us, 4011u);
  EXPECT_EQ(link::rtu_timing(115200).t1_5_us, 750u);
  EXPECT_EQ(link::rtu_timing(115200).t3_5_us, 1750u);
}

// A slave at address 1, 19200 baud, on a unit that has ticked once on the fake axis.
class RtuSlave : public ::testing::Test {
 protected:
  RtuSlave() {
    unit.tick(axis);
    axis.now_us += axis.period_us;
  }

  // Sends `frame` one character time per byte from `now_us`, then waits out 3.5 characters;
  // returns the reply (empty: none).
  Bytes exchange(const Bytes& frame) {
    for (std::uint8_t b : frame) {
      slave.on_byte(b, now_us);
      EXPECT_EQ(slave.poll(unit, now_us), 0u) << "a frame ended before its last byte";
      now_us += 573;
    }
    now_us += 2006 - 573;
    const std::size_t n = slave.poll(unit, now_us);
    now_us += 10'000;
    return Bytes(slave.reply(), slave.reply() + n);
  }

  servopneu::test::FakeAxis axis;
  Unit unit;
  link::ModbusRtuSlave<Unit> slave{{1, 19200, 11}};
  std::uint32_t now_us = 1'000'000;
};

// Built here with the CRC under test (checked against golden values above).
Bytes with_crc(Bytes frame) {
  const std::uint16_t crc = link::crc16_modbus(frame.data(), frame.size());
  frame.push_back(static_cast<std::uint8_t>(crc));
  frame.push_back(static_cast<std::uint8_t>(crc >> 8));
  return frame;
}

TEST_F(RtuSlave, ReadHoldingControlwordAndMode) {
  EXPECT_EQ(exchange({0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B}),
            (Bytes{0x01, 0x03, 0x04, 0x00, 0x00, 0x00, 0x01, 0x3B, 0xF3}));
  EXPECT_EQ(slave.counters().served, 1u);
  EXPECT_EQ(slave.counters().exceptions, 0u);
}

TEST_F(RtuSlave, ReadInputStatusword) {
  ASSERT_EQ(unit.snapshot().statusword, 0x0260);  // switch on disabled, quick stop off, remote
  EXPECT_EQ(exchange({0x01, 0x04, 0x00, 0x00, 0x00, 0x01, 0x31, 0xCA}),
            (Bytes{0x01, 0x04, 0x02, 0x02, 0x60, 0xB8, 0x78}));
}

TEST_F(RtuSlave, WriteSingleEchoesAndReachesTheUnit) {
  const Bytes request{0x01, 0x06, 0x00, 0x00, 0x00, 0x06, 0x09, 0xC8};
  EXPECT_EQ(exchange(request), request);
  EXPECT_EQ(unit.plc().controlword, 6);
}

TEST_F(RtuSlave, WriteMultipleTarget) {
  EXPECT_EQ(
      exchange({0x01, 0x10, 0x00, 0x02, 0x00, 0x02, 0x04, 0x00, 0x01, 0x86, 0xA0, 0x41, 0xAE}),
      (Bytes{0x01, 0x10, 0x00, 0x02, 0x00, 0x02, 0xE0, 0x08}));
  EXPECT_EQ(unit.plc().target_position_nm, 100000);
}

TEST_F(RtuSlave, IllegalFunction) {
  EXPECT_EQ(exchange({0x01, 0x05, 0x00, 0x00, 0xFF, 0x00, 0x8C, 0x3A}),
            (Bytes{0x01, 0x85, 0x01, 0x83, 0x50}));
  EXPECT_EQ(slave.counters().exceptions, 1u);
}

TEST_F(RtuSlave, IllegalDataAddressInTheGapAfterThePlcObjects) {
  EXPECT_EQ(exchange({0x01, 0x03, 0x00, 0x32, 0x00, 0x01, 0x25, 0xC5}),
            (Bytes{0x01, 0x83, 0x02, 0xC0, 0xF1}));
}

TEST_F(RtuSlave, IllegalDataValueForAZeroQuantityAndARefusedMode) {
  EXPECT_EQ(exchange({0x01, 0x03, 0x00, 0x00, 0x00, 0x00, 0x45, 0xCA}),
            (Bytes{0x01, 0x83, 0x03, 0x01, 0x31}));
  // Mode 0 is refused (holding 1 allows -1 and 1): nothing is written.
  EXPECT_EQ(exchange({0x01, 0x06, 0x00, 0x01, 0x00, 0x00, 0xD8, 0x0A}),
            (Bytes{0x01, 0x86, 0x03, 0x02, 0x61}));
  EXPECT_EQ(unit.plc().mode_of_operation, 1);
}

TEST_F(RtuSlave, TruncatedWriteMultipleIsIllegalDataValue) {
  // Byte count 4 but only two data bytes.
  EXPECT_EQ(exchange(with_crc({0x01, 0x10, 0x00, 0x02, 0x00, 0x02, 0x04, 0x00, 0x01})),
            with_crc({0x01, 0x90, 0x03}));
}

TEST_F(RtuSlave, CrcErrorIsNeverAnsweredNorExecuted) {
  // The write of controlword 6 with its CRC's last byte flipped.
  EXPECT_TRUE(exchange({0x01, 0x06, 0x00, 0x00, 0x00, 0x06, 0x09, 0xC9}).empty());
  EXPECT_EQ(slave.counters().crc_errors, 1u);
  EXPECT_EQ(unit.plc().controlword, 0);
}

TEST_F(RtuSlave, AnotherSlavesFrameIsIgnored) {
  EXPECT_TRUE(exchange({0x02, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x38}).empty());
  EXPECT_EQ(slave.counters().other_address, 1u);
  EXPECT_EQ(slave.counters().served, 0u);
}

TEST_F(RtuSlave, BroadcastWriteIsCarriedOutWithoutReply) {
  EXPECT_TRUE(exchange({0x00, 0x06, 0x00, 0x00, 0x00, 0x06, 0x08, 0x19}).empty());
  EXPECT_EQ(unit.plc().controlword, 6);
  EXPECT_EQ(slave.counters().broadcasts, 1u);
}

TEST_F(RtuSlave, BroadcastMayNotChangeParametersButAnAddressedWriteMay) {
  const auto& row = fw::unit::kParameterTable<float>[0];
  std::uint16_t now[2];
  fw::unit::encode_parameter(row, unit.parameters(), now);
  const auto hi = static_cast<std::uint8_t>(row.address >> 8);
  const auto lo = static_cast<std::uint8_t>(row.address);
  // The same value written back: valid, so only the origin can refuse it.
  const Bytes write = {0x10,
                       hi,
                       lo,
                       0x00,
                       0x02,
                       0x04,
                       static_cast<std::uint8_t>(now[0] >> 8),
                       static_cast<std::uint8_t>(now[0]),
                       static_cast<std::uint8_t>(now[1] >> 8),
                       static_cast<std::uint8_t>(now[1])};
  Bytes broadcast{0x00};
  broadcast.insert(broadcast.end(), write.begin(), write.end());
  EXPECT_TRUE(exchange(with_crc(broadcast)).empty());
  EXPECT_EQ(slave.counters().broadcasts, 1u);
  Bytes addressed{0x01};
  addressed.insert(addressed.end(), write.begin(), write.end());
  EXPECT_EQ(exchange(with_crc(addressed)), with_crc({0x01, 0x10, hi, lo, 0x00, 0x02}));
}

TEST_F(RtuSlave, BroadcastReadIsDropped) {
  EXPECT_TRUE(exchange(with_crc({0x00, 0x03, 0x00, 0x00, 0x00, 0x02})).empty());
  EXPECT_EQ(slave.counters().broadcasts, 0u);
  EXPECT_EQ(slave.counters().served, 0u);
}

TEST_F(RtuSlave, PersistCommandIsPendingUntilTheMainLoopCarriesItOut) {
  const Bytes save = with_crc({0x01, 0x06, 0x00, 0x64, 0x00, 0x01});
  EXPECT_EQ(exchange(save), save);
  // Holding 100 reads pending | save (0x0101) until the main loop has saved.
  EXPECT_EQ(exchange({0x01, 0x03, 0x00, 0x64, 0x00, 0x01, 0xC5, 0xD5}),
            with_crc({0x01, 0x03, 0x02, 0x01, 0x01}));
  EXPECT_EQ(unit.take_parameter_command(), fw::unit::ParameterCommand::save);
}

TEST_F(RtuSlave, FrameEndsOnlyAfterThreeAndAHalfCharactersOfSilence) {
  const Bytes request{0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B};
  std::uint32_t t = 0xFFFFF000u;  // across the wrap of the microsecond clock
  for (std::uint8_t b : request) {
    slave.on_byte(b, t);
    t += 573;
  }
  const std::uint32_t last = t - 573;
  EXPECT_EQ(slave.poll(unit, last + 2005), 0u);
  EXPECT_EQ(slave.poll(unit, last + 2006), 9u);
}

TEST_F(RtuSlave, GapOfMoreThanOneAndAHalfCharactersSpoilsTheFrame) {
  const Bytes request{0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B};
  std::uint32_t t = now_us;
  for (std::size_t i = 0; i < request.size(); ++i) {
    slave.on_byte(request[i], t);
    t += i == 3 ? 573 + 861 : 573;  // 861 us of silence after the fourth byte
  }
  EXPECT_EQ(slave.poll(unit, t + 3000), 0u);
  EXPECT_EQ(slave.counters().gap_errors, 1u);
  // The next frame is served again.
  now_us = t + 10'000;
  EXPECT_EQ(exchange(request).size(), 9u);
}

TEST_F(RtuSlave, TwoFramesSeparatedBySilenceAreTwoRequests) {
  const Bytes first{0x01, 0x06, 0x00, 0x00, 0x00, 0x06, 0x09, 0xC8};
  EXPECT_EQ(exchange(first), first);
  EXPECT_EQ(exchange({0x01, 0x03, 0x00, 0x00, 0x00, 0x02, 0xC4, 0x0B}),
            with_crc({0x01, 0x03, 0x04, 0x00, 0x06, 0x00, 0x01}));
}

}  // namespace
