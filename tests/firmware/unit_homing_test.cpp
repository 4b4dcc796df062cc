// Homing (mode 6) and the refusal of absolute moves until homed, through the register map
// as a PLC drives them, on the unit bench's plant with an end stop added: method 37
// (position := offset here), the fixed-stop search in both directions (the piston stands
// against the stop, the command bounded at homing.stop_command), a missing stop within
// the permitted travel (homing error), halt, bit 4's falling edge and quick stop
// interrupting a search, the statusword bits 13/12/10, the fault 0xFF10 for an absolute
// move while homing.required = 1, and the homing objects persisting with the blob.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace servopneu::test {
namespace {

namespace unit = fw::unit;
namespace sw = unit::sw;
using unit::ModbusException;

constexpr std::uint16_t kModeBits =
    sw::following_error | sw::set_point_acknowledge | sw::target_reached;  // 13/12/10

std::uint16_t param(const char* name) {
  const auto* d = unit::parameter_named<float>(name);
  EXPECT_NE(d, nullptr) << name;
  return d != nullptr ? d->address : 0;
}

// The bench with end stops: the piston cannot pass them (it stands still there).
struct StopBench : UnitBench<> {
  double stop_min_m = -1;
  double stop_max_m = 10;
  double max_abs_u = 0;
  void tick() override {
    UnitBench<>::tick();
    if (axis.x_m < stop_min_m) axis.x_m = stop_min_m, axis.v_m_s = 0;
    if (axis.x_m > stop_max_m) axis.x_m = stop_max_m, axis.v_m_s = 0;
    max_abs_u = std::fmax(max_abs_u, std::fabs(axis.u()));
  }
  std::int32_t input32(std::uint16_t addr) {
    std::uint16_t r[2];
    EXPECT_EQ(unit::read_input(unit, addr, 2, r), ModbusException::none);
    return static_cast<std::int32_t>((std::uint32_t{r[0]} << 16) | r[1]);
  }
  std::int32_t position_nm() { return input32(2); }
  std::uint16_t error_code() {
    std::uint16_t r[1];
    EXPECT_EQ(unit::read_input(unit, 8, 1, r), ModbusException::none);
    return r[0];
  }
  std::uint16_t mode_bits() const { return statusword() & kModeBits; }
  ModbusException mode(std::int16_t m) { return write(1, {static_cast<std::uint16_t>(m)}); }
  // Home with the method given (parameters written while disabled), bit 4 held until the
  // verdict; returns whether bit 12 (attained) came.
  bool home(std::int32_t method, std::int32_t offset_nm, int max_ms = 20000) {
    EXPECT_EQ(write32(param("homing.method"), method), ModbusException::none);
    EXPECT_EQ(write32(param("homing.offset"), offset_nm), ModbusException::none);
    if (!enable()) return false;
    EXPECT_EQ(mode(6), ModbusException::none);
    controlword(0x0F);
    controlword(0x1F);
    const bool ended = run_until([&] { return (statusword() & 0x3000) != 0; }, max_ms);
    controlword(0x0F);
    return ended && (statusword() & sw::set_point_acknowledge) != 0;
  }
};

TEST(UnitHoming, Method37SetsThePositionToTheOffsetWhereThePistonIs) {
  StopBench b;
  ASSERT_TRUE(b.home(37, 50'000'000));
  b.run_ms(100);
  EXPECT_NEAR(b.position_nm(), 50'000'000, 20'000);  // two counts of the 10 um encoder
  EXPECT_NEAR(b.axis.x_m, 0.100, 30e-6);             // the piston did not move
  EXPECT_EQ(b.mode_bits(), sw::set_point_acknowledge | sw::target_reached);  // 0/1/1
  EXPECT_TRUE(b.unit.homing().homed());
  // Profile Position in the new frame: 60 mm there is 10 mm beyond where the piston was.
  ASSERT_EQ(b.mode(1), ModbusException::none);
  b.tick();
  b.move(60'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  EXPECT_NEAR(b.axis.x_m, 0.110, 30e-6);
  EXPECT_NEAR(b.position_nm(), 60'000'000, 20'000);
}

TEST(UnitHoming, NotStartedShowsBit10AndRunningShowsNone) {
  StopBench b;
  b.stop_min_m = 0.080;
  ASSERT_EQ(b.write32(param("homing.method"), -17), ModbusException::none);
  ASSERT_TRUE(b.enable());
  ASSERT_EQ(b.mode(6), ModbusException::none);
  b.run_ms(20);
  EXPECT_EQ(b.mode_bits(), sw::target_reached);  // 0/0/1 not started
  b.controlword(0x1F);
  b.run_ms(100);
  EXPECT_EQ(b.mode_bits(), 0);  // 0/0/0 in progress
}

TEST(UnitHoming, FixedStopNegativeFindsTheStopGentlyAndSetsTheOffset) {
  StopBench b;
  b.stop_min_m = 0.080;
  ASSERT_EQ(b.write32(param("homing.stop_command"), std::bit_cast<std::int32_t>(0.1f)),
            ModbusException::none);
  ASSERT_TRUE(b.home(-17, 0));
  EXPECT_NEAR(b.axis.x_m, 0.080, 1e-6);  // against the stop
  b.run_ms(200);
  EXPECT_NEAR(b.position_nm(), 0, 20'000);
  EXPECT_LE(b.max_abs_u, 0.1 + 1e-3);  // the command stayed at the low bound
  EXPECT_EQ(b.mode_bits(), sw::set_point_acknowledge | sw::target_reached);
  // An absolute move in the homed frame: 20 mm from the stop.
  ASSERT_EQ(b.mode(1), ModbusException::none);
  b.tick();
  b.move(20'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  EXPECT_NEAR(b.axis.x_m, 0.100, 30e-6);
}

TEST(UnitHoming, FixedStopPositiveGoesTheOtherWay) {
  StopBench b;
  b.stop_max_m = 0.130;
  // Only the saturated command tells the stop here (the lag criterion set out of reach).
  ASSERT_EQ(b.write32(param("homing.stop_lag"), 1'000'000'000), ModbusException::none);
  ASSERT_TRUE(b.home(-18, 200'000'000));
  EXPECT_NEAR(b.axis.x_m, 0.130, 1e-6);
  b.run_ms(200);
  EXPECT_NEAR(b.position_nm(), 200'000'000, 20'000);
}

TEST(UnitHoming, NoStopWithinThePermittedTravelIsAHomingError) {
  StopBench b;  // no stop near: the piston would run on
  ASSERT_EQ(b.write32(param("homing.travel"), 10'000'000), ModbusException::none);
  EXPECT_FALSE(b.home(-17, 0, 10000));
  EXPECT_TRUE(b.status(sw::following_error));  // bit 13: homing error
  b.run_ms(500);
  EXPECT_EQ(b.mode_bits(), sw::following_error | sw::target_reached);  // 1/0/1 at rest
  EXPECT_FALSE(b.unit.homing().homed());
  EXPECT_GT(b.axis.x_m, 0.100 - 0.012);  // it stopped near the travel's end
  EXPECT_EQ(b.unit.state(), unit::DriveState::operation_enabled);  // no fault
}

TEST(UnitHoming, HaltBit4DownAndQuickStopInterruptTheSearch) {
  for (int how = 0; how < 3; ++how) {
    StopBench b;
    b.stop_min_m = 0.050;
    ASSERT_EQ(b.write32(param("homing.method"), -17), ModbusException::none);
    ASSERT_TRUE(b.enable());
    ASSERT_EQ(b.mode(6), ModbusException::none);
    b.controlword(0x1F);
    b.run_ms(500);
    ASSERT_TRUE(b.unit.homing().running());
    const std::uint16_t word = how == 0 ? 0x11F : (how == 1 ? 0x0F : 0x02);
    b.controlword(word);
    b.run_ms(1000);
    EXPECT_EQ(b.unit.homing().status(), unit::HomingStatus::interrupted) << how;
    EXPECT_FALSE(b.unit.homing().homed()) << how;
    const double here = b.axis.x_m;
    b.run_ms(1000);
    EXPECT_NEAR(b.axis.x_m, here, 1e-4) << how;  // stopped, far from the stop
    EXPECT_GT(b.axis.x_m, 0.080) << how;
    if (how < 2) {
      EXPECT_EQ(b.mode_bits() & ~sw::set_point_acknowledge, sw::target_reached) << how;
    }
  }
}

TEST(UnitHoming, AbsoluteMovesFaultUntilHomedWhenRequired) {
  StopBench b;
  ASSERT_EQ(b.write32(param("homing.required"), 1), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.move(120'000'000);
  b.run_ms(200);
  EXPECT_EQ(b.error_code(), 0xFF10);
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_NEAR(b.axis.x_m, 0.100, 1e-4);  // the move never started
  // Relative moves are allowed: reset, enable, +5 mm.
  b.controlword(0x00);
  b.controlword(0x80);
  b.controlword(0x00);
  ASSERT_TRUE(b.enable());
  b.move(5'000'000, 0x40);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  EXPECT_NEAR(b.axis.x_m, 0.105, 30e-6);
  // Homed (37 here, offset 0), the absolute move runs.
  ASSERT_EQ(b.mode(6), ModbusException::none);
  b.controlword(0x0F);
  b.controlword(0x1F);
  b.controlword(0x0F);
  ASSERT_TRUE(b.unit.homing().homed());
  ASSERT_EQ(b.mode(1), ModbusException::none);
  b.tick();
  b.move(10'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  // The home took the reading's count (10 um) where the piston was: 10 mm beyond it.
  EXPECT_NEAR(b.axis.x_m, 0.115, 45e-6);
  EXPECT_EQ(b.error_code(), 0);
}

TEST(UnitHoming, WithoutTheRequirementAbsoluteMovesRunInThePowerUpFrame) {
  StopBench b;  // homing.required defaults to 0
  ASSERT_TRUE(b.enable());
  b.move(120'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  EXPECT_NEAR(b.axis.x_m, 0.120, 30e-6);
}

TEST(UnitHoming, ASensorFaultForgetsTheHome) {
  StopBench b;
  ASSERT_TRUE(b.home(37, 0));
  ASSERT_TRUE(b.unit.homing().homed());
  b.axis.illegal_transitions = 1000;
  b.run_ms(20);
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_FALSE(b.unit.homing().homed());
}

TEST(UnitHoming, HomingObjectsPersistWithTheParameterSet) {
  StopBench b;
  ASSERT_EQ(b.write32(param("homing.offset"), -7'000'000), ModbusException::none);
  ASSERT_EQ(b.write32(param("homing.method"), -18), ModbusException::none);
  ASSERT_EQ(b.write32(param("homing.required"), 1), ModbusException::none);
  std::uint8_t blob[unit::kParameterBlobSize<float>];
  const std::size_t size = b.unit.save_parameter_blob(blob, sizeof blob);
  ASSERT_GT(size, 0u);
  StopBench fresh;
  ASSERT_TRUE(fresh.unit.load_parameter_blob(blob, size));
  EXPECT_EQ(fresh.unit.parameters().homing.offset_nm, -7'000'000);
  EXPECT_EQ(fresh.unit.parameters().homing.method, -18);
  EXPECT_EQ(fresh.unit.parameters().homing.required, 1);
  // An unsupported method is refused with the range's neighbours.
  EXPECT_EQ(b.write32(param("homing.method"), 1), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(param("homing.method"), 35), ModbusException::illegal_data_value);
}

}  // namespace
}  // namespace servopneu::test
