// The register map: addresses, word order, range checks, atomic writes, the parameter
// table and its persistence blob.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "firmware/unit/parameters/parameter_blob.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

namespace blocks = servopneu::fw::dictionary::holding;

// One past the last parameter object's registers.
constexpr std::uint16_t kParamEnd = kParameterTable<float>.back().address + 2;
// The longest run of adjacent objects
// (the fuzzy rule table: 136 registers), where the largest Modbus quantities fit.
constexpr std::uint16_t kLongRun = blocks::kFuzzyPd.first;

std::uint16_t param_addr(const char* name) {
  if (const auto* d = parameter_named(name)) return d->address;
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

TEST(RegisterMap, HoldingDefaultsAndWordOrder) {
  UnitBench<> b;
  std::uint16_t r[17];
  ASSERT_EQ(read_holding(b.unit, 0, 17, r), ModbusException::none);
  EXPECT_EQ(r[1], 1);  // profile position
  ASSERT_EQ(b.write32(2, -123456789), ModbusException::none);
  read_holding(b.unit, 2, 2, r);
  const auto u = static_cast<std::uint32_t>(-123456789);
  EXPECT_EQ(r[0], u >> 16);  // high word first
  EXPECT_EQ(r[1], u & 0xFFFF);
  EXPECT_EQ(b.unit.plc().target_position_nm, -123456789);
}

TEST(RegisterMap, IllegalAddresses) {
  UnitBench<> b;
  std::uint16_t r[125];
  EXPECT_EQ(read_holding(b.unit, 18, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_holding(b.unit, 17, 2, r), ModbusException::illegal_data_address);  // runs off
  EXPECT_EQ(read_holding(b.unit, 99, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_holding(b.unit, 100, 2, r), ModbusException::illegal_data_address);  // 101 gap
  EXPECT_EQ(read_holding(b.unit, kParamEnd, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_holding(b.unit, 65535, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_input(b.unit, 14, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_input(b.unit, 10, 10, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_input(b.unit, 99, 2, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_input(b.unit, 117, 2, r), ModbusException::illegal_data_address);
  const std::uint16_t v[3] = {0, 0, 0};
  EXPECT_EQ(write_holding(b.unit, 18, 1, v), ModbusException::illegal_data_address);
  EXPECT_EQ(write_holding(b.unit, 16, 3, v), ModbusException::illegal_data_address);
  EXPECT_EQ(b.unit.plc().watchdog_ms, 0);  // nothing of the failed write applied
  // Every mapped read succeeds.
  EXPECT_EQ(read_holding(b.unit, kLongRun, 125, r), ModbusException::none);
  // The gaps between and inside the blocks are not mapped.
  EXPECT_EQ(read_holding(b.unit, 110, 2, r), ModbusException::illegal_data_address);  // old map
  EXPECT_EQ(read_holding(b.unit, 999, 1, r), ModbusException::illegal_data_address);
  EXPECT_EQ(read_holding(b.unit, 1000, 2, r), ModbusException::none);
  EXPECT_EQ(read_holding(b.unit, 1404, 1, r), ModbusException::illegal_data_address);  // drivers
  EXPECT_EQ(read_holding(b.unit, 1498, 4, r), ModbusException::illegal_data_address);  // runs on
  EXPECT_EQ(read_input(b.unit, 0, 14, r), ModbusException::none);
  EXPECT_EQ(read_input(b.unit, 100, 18, r), ModbusException::none);
}

TEST(RegisterMap, IllegalQuantities) {
  UnitBench<> b;
  std::uint16_t r[130] = {};
  EXPECT_EQ(read_holding(b.unit, 0, 0, r), ModbusException::illegal_data_value);
  EXPECT_EQ(read_holding(b.unit, kLongRun, 126, r), ModbusException::illegal_data_value);
  EXPECT_EQ(write_holding(b.unit, kLongRun, 124, r), ModbusException::illegal_data_value);
  EXPECT_EQ(read_input(b.unit, 0, 0, r), ModbusException::illegal_data_value);
  EXPECT_EQ(read_input(b.unit, 0, 126, r), ModbusException::illegal_data_value);
}

TEST(RegisterMap, TheLargestQuantitiesModbusAllowsAreServed) {
  // Modbus V1.1b3: up to 125 registers per read, 123 per write (6.3, 6.12).
  UnitBench<> b;
  ASSERT_GE(2 * std::size(servopneu::fw::control::kFuzzyPdRows<float>), 125u);
  std::uint16_t r[125] = {};
  ASSERT_EQ(read_holding(b.unit, kLongRun, 125, r), ModbusException::none);
  // Rewriting 123 registers with what they hold is valid and leaves them as they were.
  EXPECT_EQ(write_holding(b.unit, kLongRun, 123, r), ModbusException::none);
  std::uint16_t again[125] = {};
  ASSERT_EQ(read_holding(b.unit, kLongRun, 125, again), ModbusException::none);
  EXPECT_TRUE(std::equal(r, r + 125, again));
  EXPECT_EQ(write_holding(b.unit, kLongRun, 124, r), ModbusException::illegal_data_value);
}

TEST(RegisterMap, IllegalValuesChangeNothing) {
  UnitBench<> b;
  EXPECT_EQ(b.write(1, {3}), ModbusException::illegal_data_value);  // mode 3 unsupported
  // A multi-register write with one bad value: the good ones are not applied either.
  EXPECT_EQ(b.write(0, {0x06, 2, 0, 1000}), ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.plc().controlword, 0);
  EXPECT_EQ(b.unit.plc().target_position_nm, 0);
  // Profile velocity beyond int32.
  EXPECT_EQ(b.write(4, {0x8000, 0}), ModbusException::illegal_data_value);
  // Parameters: out of range, not integral, NaN, cross-row rule.
  const std::uint16_t vmax = param_addr("max_velocity");
  EXPECT_EQ(b.write32(vmax, 0), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(vmax, 6'000'000), ModbusException::illegal_data_value);
  const std::uint16_t limit = param_addr("valve_limit");
  std::uint16_t f[2];
  put_f32(f, std::nanf(""));
  EXPECT_EQ(b.write(limit, {f[0], f[1]}), ModbusException::illegal_data_value);
  put_f32(f, 1.5f);
  EXPECT_EQ(b.write(limit, {f[0], f[1]}), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(param_addr("soft_limit_min"), 196'000'000),
            ModbusException::illegal_data_value);  // above soft_limit_max
  EXPECT_EQ(b.write32(param_addr("quick_stop_option"), 4), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write(regs::kHoldingParamCommand, {9}), ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 300'000u);
  EXPECT_EQ(b.unit.parameters().unit.valve_limit, 1.0f);
  EXPECT_EQ(b.unit.parameters().unit.soft_limit_min_nm, 5'000'000);
}

TEST(RegisterMap, ParametersRoundTripBitExact) {
  UnitBench<> b;
  std::uint16_t f[2];
  put_f32(f, 0.8125f);
  ASSERT_EQ(b.write(param_addr("valve_limit"), {f[0], f[1]}), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.valve_limit, 0.8125f);
  ASSERT_EQ(b.write32(param_addr("soft_limit_max"), 150'000'001), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.soft_limit_max_nm, 150'000'001);
  ASSERT_EQ(b.write32(param_addr("estimator_kind"), 3), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().estimator.kind, servopneu::fw::estimation::EstimatorKind::kalman);
  std::uint16_t r[2];
  read_holding(b.unit, param_addr("soft_limit_max"), 2, r);
  EXPECT_EQ(get_i32(r), 150'000'001);
  // Writing two rows at once is one atomic write: both or neither.
  const std::uint16_t lo = param_addr("soft_limit_min");
  std::uint16_t both[4];
  put_i32(both, 160'000'000);      // min above the new max...
  put_i32(both + 2, 170'000'000);  // ...but valid together with it
  ASSERT_EQ(write_holding(b.unit, lo, 4, both), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.soft_limit_min_nm, 160'000'000);
  EXPECT_EQ(b.unit.parameters().unit.soft_limit_max_nm, 170'000'000);
}

TEST(RegisterMap, EveryTableRowDefaultIsInRange) {
  const UnitParameters<float> defaults{};
  for (const auto& d : kParameterTable<float>) {
    EXPECT_TRUE(value_in_range(d, d.get(defaults))) << d.name;
  }
  EXPECT_TRUE(parameters_valid(defaults));
}

TEST(RegisterMap, InputRegistersReflectTheSnapshot) {
  UnitBench<> b;
  b.axis.pressures = true;
  b.axis.pa_pa = 5.5e5;
  ASSERT_TRUE(b.enable());
  std::uint16_t r[14];
  ASSERT_EQ(read_input(b.unit, 0, 14, r), ModbusException::none);
  const auto& s = b.unit.snapshot();
  EXPECT_EQ(r[0], s.statusword);
  EXPECT_EQ(r[1], 1);
  EXPECT_EQ(get_i32(r + 2), s.position_nm);
  EXPECT_NEAR(get_i32(r + 2), 100'000'000, 10'000);
  EXPECT_EQ(get_i32(r + 6), s.following_error_nm);
  EXPECT_EQ(r[8], 0);
  EXPECT_NEAR(r[9], 5500, 2);  // mbar absolute
  EXPECT_EQ(get_u32(r + 12), s.cycle);
  std::uint16_t ext[18];
  ASSERT_EQ(read_input(b.unit, 100, 18, ext), ModbusException::none);
  EXPECT_EQ(get_u32(ext), 2000u);  // last period
  EXPECT_EQ(ext[14], kParameterLayoutVersion);
  EXPECT_EQ(ext[15], kParameterCount<float>);
  EXPECT_EQ(get_i32(ext + 16), s.target_nm);
}

TEST(RegisterMap, FactoryDefaultsCommand) {
  UnitBench<> b;
  ASSERT_EQ(b.write32(param_addr("max_velocity"), 100'000), ModbusException::none);
  ASSERT_EQ(b.write(regs::kHoldingParamCommand, {3}), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 300'000u);
  // Save and load wait for the host; the status register says so.
  ASSERT_EQ(b.write(regs::kHoldingParamCommand, {1}), ModbusException::none);
  std::uint16_t st = 0;
  read_holding(b.unit, regs::kHoldingParamCommand, 1, &st);
  EXPECT_EQ(st, param_status::pending | 1);
  EXPECT_EQ(b.unit.take_parameter_command(), ParameterCommand::save);
  b.unit.finish_parameter_command(ParameterCommand::save, false);
  read_holding(b.unit, regs::kHoldingParamCommand, 1, &st);
  EXPECT_EQ(st, param_status::failed | 1);
}

TEST(ParameterBlob, RoundTripAndEveryKindOfDamage) {
  UnitParameters<float> p{};
  p.unit.max_velocity_um_s = 123'456;
  p.estimator.levant.lambda1 = 1.75f;
  std::uint8_t blob[kParameterBlobSize<float>];
  ASSERT_EQ(serialize_parameters(p, blob, sizeof blob), sizeof blob);
  UnitParameters<float> q{};
  ASSERT_EQ(deserialize_parameters(blob, sizeof blob, q), BlobStatus::ok);
  EXPECT_EQ(q.unit.max_velocity_um_s, 123'456u);
  EXPECT_EQ(q.estimator.levant.lambda1, 1.75f);

  UnitParameters<float> untouched{};
  EXPECT_EQ(deserialize_parameters(blob, sizeof blob - 1, untouched), BlobStatus::too_short);
  for (std::size_t i = 0; i < sizeof blob; ++i) {  // any single bit flip is caught
    std::uint8_t copy[sizeof blob];
    std::memcpy(copy, blob, sizeof blob);
    copy[i] ^= 0x10;
    EXPECT_NE(deserialize_parameters(copy, sizeof copy, untouched), BlobStatus::ok) << i;
  }
  EXPECT_EQ(untouched.unit.max_velocity_um_s, 300'000u);
  // A valid CRC over an out-of-range value is still refused.
  UnitParameters<float> bad{};
  bad.unit.max_velocity_um_s = 0;
  serialize_parameters(bad, blob, sizeof blob);
  EXPECT_EQ(deserialize_parameters(blob, sizeof blob, untouched), BlobStatus::bad_value);
}

TEST(ParameterBlob, Crc32MatchesTheStandardCheckValue) {
  const std::uint8_t check[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
  EXPECT_EQ(crc32(check, sizeof check), 0xCBF43926u);  // CRC-32/ISO-HDLC check value
}

}  // namespace

namespace {

// The default unit runs the LawBank; choosing the law and its gains through the map is
// what a PLC or the operating window does.
TEST(RegisterMap, LawChoiceAndGainsThroughTheMapDriveTheLawBank) {
  servopneu::test::FakeAxis axis;
  PositioningUnit<float> unit;
  auto write_i32 = [&](const char* name, std::int32_t v) {
    std::uint16_t r[2];
    put_i32(r, v);
    return write_holding(unit, param_addr(name), 2, r);
  };
  auto write_f32 = [&](const char* name, float v) {
    std::uint16_t r[2];
    put_f32(r, v);
    return write_holding(unit, param_addr(name), 2, r);
  };
  ASSERT_EQ(write_i32("law_kind", static_cast<int>(servopneu::fw::control::LawKind::pid)),
            ModbusException::none);
  for (const auto& row : servopneu::test::kBenchPid) {
    ASSERT_EQ(write_f32(row.name, row.value), ModbusException::none) << row.name;
  }
  EXPECT_EQ(unit.law().selected(), servopneu::fw::control::LawKind::pid);
  EXPECT_EQ(unit.law().params().pid.gains.ki_per_m_s, 0.0f);
  // The law's own range rules hold: u_min above u_max is refused.
  EXPECT_EQ(write_f32("pid.u_min", 1.0f), ModbusException::illegal_data_value);
  EXPECT_EQ(write_i32("law_kind", static_cast<int>(servopneu::fw::control::kLawKindCount)),
            ModbusException::illegal_data_value);

  auto tick = [&] {
    unit.tick(axis);
    axis.advance();
  };
  auto cw = [&](std::uint16_t v) {
    write_holding(unit, 0, 1, &v);
    tick();
  };
  for (int i = 0; i < 5; ++i) tick();
  cw(0x06);
  cw(0x07);
  cw(0x0F);
  ASSERT_EQ(unit.snapshot().statusword & 0x6F, 0x27);
  std::uint16_t target[2];
  put_i32(target, 140'000'000);
  write_holding(unit, 2, 2, target);
  cw(0x1F);
  cw(0x0F);
  for (int i = 0; i < 1500 && !(unit.snapshot().statusword & sw::target_reached); ++i) tick();
  EXPECT_TRUE(unit.snapshot().statusword & sw::target_reached);
  EXPECT_NEAR(axis.x_m, 0.140, 30e-6);
}

TEST(RegisterMap, TableCoversEveryLawAndFitsTheAddressSpace) {
  EXPECT_GT(kParameterCount<float>, 200u);
  EXPECT_LE(kParamEnd, blocks::kRecords.last + 1);
  // Names are unique: the documentation and tools address rows by name.
  for (std::size_t i = 0; i < kParameterCount<float>; ++i) {
    for (std::size_t j = i + 1; j < kParameterCount<float>; ++j) {
      EXPECT_STRNE(kParameterTable<float>[i].name, kParameterTable<float>[j].name);
    }
  }
}

}  // namespace
