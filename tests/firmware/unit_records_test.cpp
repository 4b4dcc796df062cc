// Position records (mode -2) through the register map as a PLC drives them, on the unit
// bench: the table's addresses, a chain of three records (absolute, relative with a dwell,
// after a time), the hand-over at a position before the target, a record that cannot run
// (bit 13), halt interrupting a chain, an absolute record refused until homed, and the
// table persisting with the parameter blob.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace servopneu::test {
namespace {

namespace unit = fw::unit;
namespace sw = unit::sw;
using unit::ModbusException;

std::uint16_t field(int record, const char* name) {
  const std::string full = "record." + std::to_string(record) + "." + name;
  const auto* d = unit::parameter_named<float>(full.c_str());
  EXPECT_NE(d, nullptr) << full;
  return d != nullptr ? d->address : 0;
}

struct RecordBench : UnitBench<> {
  std::vector<std::int32_t> targets_seen;  // each new active target, in order
  double max_x_m = 0;
  void tick() override {
    UnitBench<>::tick();
    const std::int32_t t = unit.snapshot().target_nm;
    if (targets_seen.empty() || targets_seen.back() != t) targets_seen.push_back(t);
    max_x_m = std::fmax(max_x_m, axis.x_m);
  }
  void set(int record, const char* name, std::int32_t value) {
    ASSERT_EQ(write32(field(record, name), value), ModbusException::none) << record << name;
  }
  // Mode -2, record `number` in holding 17, bit 4 up (acknowledged by bit 12), then down.
  void start(std::uint16_t number) {
    ASSERT_EQ(write(1, {static_cast<std::uint16_t>(-2)}), ModbusException::none);
    ASSERT_EQ(write(17, {number}), ModbusException::none);
    controlword(0x0F);
    controlword(0x1F);
    EXPECT_TRUE(status(sw::set_point_acknowledge));
    controlword(0x0F);
    EXPECT_FALSE(status(sw::set_point_acknowledge));
  }
};

TEST(UnitRecords, SixtyFourRecordsOfTenObjectsInTheRecordsBlock) {
  EXPECT_EQ(field(1, "target"), 4000);
  EXPECT_EQ(field(1, "mode"), 4018);
  EXPECT_EQ(field(2, "target"), 4024);
  EXPECT_EQ(field(64, "next"), 4000 + 24 * 63 + 12);
  EXPECT_EQ(unit::parameter_named<float>("record.65.target"), nullptr);
  RecordBench b;
  EXPECT_EQ(b.write32(field(1, "next"), 65), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(field(1, "condition"), 3), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write(17, {65}), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write(17, {0}), ModbusException::illegal_data_value);
}

TEST(UnitRecords, AChainOfThreeRecordsRunsToItsEnd) {
  RecordBench b;
  // 1: absolute 130 mm, motion complete -> 2; 2: relative -20 mm, dwell 200 ms -> 3;
  // 3: absolute 90 mm at 50 mm/s, ends the chain.
  b.set(1, "target", 130'000'000);
  b.set(1, "next", 2);
  b.set(2, "target", -20'000'000);
  b.set(2, "relative", 1);
  b.set(2, "dwell", 200);
  b.set(2, "next", 3);
  b.set(3, "target", 90'000'000);
  b.set(3, "velocity", 50'000);
  ASSERT_TRUE(b.enable());
  b.start(1);
  EXPECT_FALSE(b.status(sw::target_reached));  // running: bit 10 low
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 10000));
  EXPECT_EQ(b.unit.records().status(), unit::RecordStatus::done);
  EXPECT_EQ(b.unit.records().number(), 3);
  EXPECT_EQ(b.unit.records().started_count(), 3u);
  EXPECT_NEAR(b.axis.x_m, 0.090, 30e-6);
  EXPECT_NEAR(b.max_x_m, 0.130, 1e-3);  // record 1 was reached before record 2 began
  ASSERT_GE(b.targets_seen.size(), 4u);
  const std::vector<std::int32_t> want = {130'000'000, 110'000'000, 90'000'000};
  const std::vector<std::int32_t> got(b.targets_seen.end() - 3, b.targets_seen.end());
  EXPECT_EQ(got, want);
}

TEST(UnitRecords, TheDwellHoldsTheNextRecordBack) {
  RecordBench b;
  b.set(1, "target", 110'000'000);
  b.set(1, "dwell", 500);
  b.set(1, "next", 2);
  b.set(2, "target", 100'000'000);
  ASSERT_TRUE(b.enable());
  b.start(1);
  ASSERT_TRUE(b.run_until([&] { return b.unit.snapshot().target_nm == 100'000'000; }, 10000));
  // The unit has been at 110 mm for the dwell before record 2's target came.
  EXPECT_NEAR(b.axis.x_m, 0.110, 50e-6);
  EXPECT_EQ(b.unit.records().number(), 2);
}

TEST(UnitRecords, AfterATimeAndAtAPositionHandOverBeforeTheTarget) {
  RecordBench b;
  // 1: towards 180 mm, hand over at 130 mm to 2; 2: towards 60 mm at 50 mm/s, hand over
  // 300 ms after it started to 3; 3: to 120 mm.
  b.set(1, "target", 180'000'000);
  b.set(1, "condition", 2);
  b.set(1, "condition_value", 130'000'000);
  b.set(1, "next", 2);
  b.set(2, "target", 60'000'000);
  b.set(2, "velocity", 50'000);
  b.set(2, "condition", 1);
  b.set(2, "condition_value", 300);
  b.set(2, "next", 3);
  b.set(3, "target", 120'000'000);
  ASSERT_TRUE(b.enable());
  b.start(1);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 10000));
  EXPECT_NEAR(b.axis.x_m, 0.120, 30e-6);
  EXPECT_LT(b.max_x_m, 0.160);  // record 1 never reached 180 mm
  EXPECT_GT(b.max_x_m, 0.129);
  EXPECT_EQ(b.unit.records().started_count(), 3u);
}

TEST(UnitRecords, AForceRecordWithoutPressureSensorsIsRefused) {
  RecordBench b;  // the bench axis has no pressure sensors
  b.set(5, "mode", 1);
  b.set(5, "force", 100);
  b.set(5, "target", 120'000'000);
  EXPECT_EQ(field(5, "force"), 4000 + 24 * 4 + 20);
  ASSERT_TRUE(b.enable());
  ASSERT_EQ(b.write(1, {static_cast<std::uint16_t>(-2)}), ModbusException::none);
  ASSERT_EQ(b.write(17, {5}), ModbusException::none);
  b.controlword(0x0F);
  b.controlword(0x1F);  // refused in this tick: the fault, no acknowledge
  b.controlword(0x0F);
  b.run_ms(50);
  EXPECT_EQ(b.unit.records().status(), unit::RecordStatus::interrupted);
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_EQ(b.unit.snapshot().error_code, unit::ErrorCode::force_without_pressure_sensors);
  EXPECT_NEAR(b.axis.x_m, 0.100, 1e-4);
}

TEST(UnitRecords, HaltInterruptsTheChain) {
  RecordBench b;
  b.set(1, "target", 180'000'000);
  b.set(1, "velocity", 50'000);
  b.set(1, "next", 2);
  b.set(2, "target", 100'000'000);
  ASSERT_TRUE(b.enable());
  b.start(1);
  b.run_ms(300);
  b.controlword(0x10F);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 2000));
  EXPECT_EQ(b.unit.records().status(), unit::RecordStatus::interrupted);
  b.run_ms(300);  // the piston settles at the braked demand
  const double here = b.axis.x_m;
  b.controlword(0x0F);  // release: the chain does not resume
  b.run_ms(1000);
  EXPECT_NEAR(b.axis.x_m, here, 1e-4);
  EXPECT_LT(here, 0.150);
}

TEST(UnitRecords, AnAbsoluteRecordFaultsUntilHomedWhenRequired) {
  RecordBench b;
  ASSERT_EQ(b.write32(unit::parameter_named<float>("homing.required")->address, 1),
            ModbusException::none);
  b.set(1, "target", 130'000'000);
  b.set(2, "target", 10'000'000);
  b.set(2, "relative", 1);
  ASSERT_TRUE(b.enable());
  ASSERT_EQ(b.write(1, {static_cast<std::uint16_t>(-2)}), ModbusException::none);
  ASSERT_EQ(b.write(17, {1}), ModbusException::none);
  b.controlword(0x0F);
  b.controlword(0x1F);
  b.controlword(0x0F);
  b.run_ms(100);
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_EQ(b.unit.snapshot().error_code, unit::ErrorCode::homing_required);
  EXPECT_NEAR(b.axis.x_m, 0.100, 1e-4);
  b.controlword(0x00);
  b.controlword(0x80);
  b.controlword(0x00);
  ASSERT_TRUE(b.enable());
  b.start(2);  // relative: allowed
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 5000));
  EXPECT_NEAR(b.axis.x_m, 0.110, 30e-6);
}

TEST(UnitRecords, TheTablePersistsWithTheParameterSet) {
  RecordBench b;
  b.set(64, "target", -123'456);
  b.set(64, "next", 1);
  b.set(33, "condition", 2);
  std::uint8_t blob[unit::kParameterBlobSize<float>];
  const std::size_t size = b.unit.save_parameter_blob(blob, sizeof blob);
  RecordBench fresh;
  ASSERT_TRUE(fresh.unit.load_parameter_blob(blob, size));
  EXPECT_EQ(fresh.unit.parameters().records.records[63].target_nm, -123'456);
  EXPECT_EQ(fresh.unit.parameters().records.records[63].next, 1);
  EXPECT_EQ(fresh.unit.parameters().records.records[32].condition, 2);
}

}  // namespace
}  // namespace servopneu::test
