// Who may write what (docs/plc.md): the safe state stays safe whatever a client writes,
// a broadcast changes no parameter, input 11 shows what the DAC really puts out, and a
// cycle_time the host does not tick at is refused.
#include <gtest/gtest.h>

#include <cstring>

#include "tests/firmware/unit_test_bench.hpp"

namespace {

using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

std::uint16_t param_addr(const char* name) {
  for (std::size_t k = 0; k < kParameterCount<float>; ++k) {
    if (std::strcmp(kParameterTable<float>[k].name, name) == 0) {
      return kParameterTable<float>[k].address;
    }
  }
  ADD_FAILURE() << "no parameter " << name;
  return 0;
}

template <typename Bench>
ModbusException write_f32(Bench& b, const char* name, float value,
                          RequestOrigin origin = RequestOrigin::plc) {
  std::uint16_t r[2];
  put_f32(r, value);
  return write_holding(b.unit, param_addr(name), 2, r, origin);
}

TEST(SafeState, AValveNullFarFromTheCentreIsRefused) {
  UnitBench<> b;
  b.run_ms(10);  // Switch on disabled: parameters writable
  // 0 V would drive the piston into the end stop while the unit shows its safe command.
  EXPECT_EQ(write_f32(b, "valve_null", 0.0f), ModbusException::illegal_data_value);
  EXPECT_EQ(write_f32(b, "valve_null", 10.0f), ModbusException::illegal_data_value);
  EXPECT_EQ(write_f32(b, "valve_null", 4.7f), ModbusException::illegal_data_value);
  EXPECT_FLOAT_EQ(b.unit.parameters().valve.null_v, 5.0f);
  // A calibration within the band is what the row is for.
  EXPECT_EQ(write_f32(b, "valve_null", 4.9f), ModbusException::none);
  EXPECT_EQ(write_f32(b, "valve_null", 5.25f), ModbusException::none);
}

TEST(SafeState, ASafeCommandThatDrivesIsRefused) {
  UnitBench<> b;
  b.run_ms(10);
  EXPECT_EQ(write_f32(b, "safe_valve_command", 1.0f), ModbusException::illegal_data_value);
  EXPECT_EQ(write_f32(b, "safe_valve_command", -0.5f), ModbusException::illegal_data_value);
  EXPECT_EQ(write_f32(b, "safe_valve_command", 0.07f), ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.parameters().unit.safe_valve_command, 0.0f);
  EXPECT_EQ(write_f32(b, "safe_valve_command", -0.0625f), ModbusException::none);
}

TEST(SafeState, ABroadcastChangesNoParameterButMayCommand) {
  UnitBench<> b;
  b.run_ms(10);
  EXPECT_EQ(write_f32(b, "valve_null", 4.9f, RequestOrigin::plc_broadcast),
            ModbusException::illegal_data_value);
  EXPECT_FLOAT_EQ(b.unit.parameters().valve.null_v, 5.0f);
  const std::uint16_t save = 1;
  EXPECT_EQ(
      write_holding(b.unit, regs::kHoldingParamCommand, 1, &save, RequestOrigin::plc_broadcast),
      ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.take_parameter_command(), ParameterCommand::none);
  // The PLC objects stay open to a broadcast (e.g. a quick stop to every unit on the line).
  const std::uint16_t shutdown = 0x06;
  EXPECT_EQ(write_holding(b.unit, 0, 1, &shutdown, RequestOrigin::plc_broadcast),
            ModbusException::none);
  EXPECT_EQ(b.unit.plc().controlword, 0x06);
}

TEST(SafeState, Input11IsTheRealDacOutputAroundTheNominalCentre) {
  UnitBench<> b;
  b.run_ms(10);
  ASSERT_EQ(write_f32(b, "valve_null", 4.75f), ModbusException::none);
  b.run_ms(10);
  // Switch on disabled: the safe command 0, i.e. the calibrated null, 4.75 V at the DAC.
  ASSERT_EQ(b.unit.state(), DriveState::switch_on_disabled);
  std::uint16_t r[14];
  ASSERT_EQ(read_input(b.unit, 0, 14, r), ModbusException::none);
  EXPECT_EQ(static_cast<std::int16_t>(r[11]), -250);
  const double dac_v = b.axis.last_code / 65535.0 * 10.0;
  EXPECT_NEAR(static_cast<std::int16_t>(r[11]), (dac_v - 5.0) * 1000.0, 1.0);
}

TEST(CycleTime, APeriodTheHostDoesNotTickAtIsRefused) {
  UnitBench<> b;
  b.run_ms(10);
  const std::uint16_t cycle = param_addr("cycle_time");
  EXPECT_EQ(b.write32(cycle, 100'000), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(cycle, 1000), ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.parameters().unit.cycle_us, 2000u);
  EXPECT_EQ(b.write32(cycle, 2000), ModbusException::none);  // the tick it runs at
  // A host that ticks at 1 ms says so; then 1 ms is the one accepted value.
  ASSERT_TRUE(b.unit.set_tick_period_us(1000));
  EXPECT_EQ(b.unit.parameters().unit.cycle_us, 1000u);
  EXPECT_EQ(b.write32(cycle, 2000), ModbusException::illegal_data_value);
  EXPECT_EQ(b.write32(cycle, 1000), ModbusException::none);
  // Factory defaults keep the host's tick.
  const std::uint16_t defaults = 3;
  EXPECT_EQ(b.write(regs::kHoldingParamCommand, {defaults}), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.cycle_us, 1000u);
  EXPECT_FALSE(b.unit.set_tick_period_us(50));  // below the row's range
}

}  // namespace
