// The positioning unit end to end: the tick runs against a fake Hal and a small plant,
// driven through the register map as a PLC would drive it.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/firmware/unit_test_bench.hpp"

namespace {

using servopneu::test::NanInjectingPid;
using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

constexpr std::uint16_t kClosedCentreCode = 32768;  // 5 V of the default DAC calibration

std::uint16_t state_of(std::uint16_t sw) {
  return sw & 0x6F;
}

TEST(PositioningUnit, EnableSequenceAndHold) {
  UnitBench<> b;
  b.run_ms(4);
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);  // switch on disabled
  b.controlword(0x06);
  EXPECT_EQ(state_of(b.statusword()), 0x21);
  b.controlword(0x07);
  EXPECT_EQ(state_of(b.statusword()), 0x23);
  b.controlword(0x0F);
  EXPECT_EQ(state_of(b.statusword()), 0x27);
  EXPECT_TRUE(b.status(sw::remote | sw::voltage_enabled));
  const double x0 = b.axis.x_m;
  b.run_ms(500);
  EXPECT_NEAR(b.axis.x_m, x0, 20e-6);  // holds the present position
  EXPECT_TRUE(b.status(sw::target_reached));
}

TEST(PositioningUnit, ValveIsAtTheSafeCommandUnlessEnabled) {
  UnitBench<> b;
  b.run_ms(10);
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  b.controlword(0x06);
  b.controlword(0x07);
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  EXPECT_EQ(b.unit.snapshot().valve_mv, 0);
}

TEST(PositioningUnit, AbsoluteMoveHandshakeAndExactStop) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.run_ms(100);
  ASSERT_TRUE(b.status(sw::target_reached));
  b.write32(2, 150'000'000);
  b.controlword(0x1F);
  EXPECT_TRUE(b.status(sw::set_point_acknowledge));
  EXPECT_FALSE(b.status(sw::target_reached));
  b.controlword(0x0F);
  EXPECT_FALSE(b.status(sw::set_point_acknowledge));
  // Bit 10 only after the position stayed in the window for the window time (20 ms).
  const PlcObjects& plc = b.unit.plc();
  int first_in_window = -1;
  int reached_at = -1;
  for (int i = 0; i < 1500 && reached_at < 0; ++i) {
    b.tick();
    const auto& s = b.unit.snapshot();
    const bool in_window =
        std::abs(s.position_nm - 150'000'000) <= static_cast<int>(plc.position_window_nm);
    if (!in_window) first_in_window = -1;
    if (in_window && first_in_window < 0) first_in_window = i;
    if (b.status(sw::target_reached)) reached_at = i;
  }
  ASSERT_GE(reached_at, 0) << "target not reached within 3 s";
  EXPECT_GE((reached_at - first_in_window) * 2, plc.position_window_time_ms - 2);
  EXPECT_NEAR(b.axis.x_m, 0.150, 30e-6);
  EXPECT_EQ(b.unit.snapshot().target_nm, 150'000'000);
}

TEST(PositioningUnit, TargetReachedFallsWhenThePistonLeaves) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.run_ms(200);
  ASSERT_TRUE(b.status(sw::target_reached));
  b.axis.x_m += 0.002;  // pushed away by a load
  b.tick();
  b.tick();
  EXPECT_FALSE(b.status(sw::target_reached));
}

TEST(PositioningUnit, RelativeMovesAreExact) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  const std::int32_t start = b.unit.snapshot().target_nm;
  b.move(10'000'000, cw::relative);
  EXPECT_EQ(b.unit.snapshot().target_nm, start + 10'000'000);
  b.run_ms(600);
  b.move(-3'000'001, cw::relative);
  EXPECT_EQ(b.unit.snapshot().target_nm, start + 6'999'999);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 3000));
  EXPECT_NEAR(b.axis.x_m * 1e9, start + 6'999'999, 30'000);
}

TEST(PositioningUnit, SoftwareLimitClampsAndSetsBit11) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(300'000'000);
  EXPECT_EQ(b.unit.snapshot().target_nm, 195'000'000);
  EXPECT_TRUE(b.status(sw::internal_limit_active));
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 3000));
  EXPECT_LT(b.axis.x_m, 0.19505);
  b.move(120'000'000);
  EXPECT_FALSE(b.status(sw::internal_limit_active));
}

TEST(PositioningUnit, ChangeSetImmediatelyRetargetsMidMove) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(180'000'000);
  b.run_ms(100);
  const double x_mid = b.axis.x_m;
  EXPECT_GT(x_mid, 0.1005);
  b.move(110'000'000, cw::change_set_immediately);
  EXPECT_EQ(b.unit.snapshot().target_nm, 110'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 3000));
  EXPECT_NEAR(b.axis.x_m, 0.110, 30e-6);
}

TEST(PositioningUnit, HaltStopsAndReleaseContinues) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(180'000'000);
  b.run_ms(100);
  b.controlword(0x0F | cw::halt);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 1000));
  const double x_halt = b.axis.x_m;
  EXPECT_LT(x_halt, 0.170);
  b.run_ms(200);
  EXPECT_NEAR(b.axis.x_m, x_halt, 0.002);
  b.controlword(0x0F);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 3000));
  EXPECT_NEAR(b.axis.x_m, 0.180, 30e-6);
}

TEST(PositioningUnit, QuickStopBrakesThenSwitchOnDisabled) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(190'000'000);
  b.run_ms(150);
  b.controlword(0x02);
  EXPECT_EQ(state_of(b.statusword()), 0x07);  // quick stop active
  EXPECT_FALSE(b.status(sw::quick_stop_n));
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & 0x4F) == 0x40; }, 1000));
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  EXPECT_LT(b.axis.x_m, 0.180);
}

TEST(PositioningUnit, FollowingErrorTimesOutIntoFault) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.write32(13, 5'000'000);  // 5 mm window
  b.write(15, {100});        // 100 ms timeout
  b.axis.stuck = true;
  b.move(190'000'000);
  int outside_ms = 0;
  while (!b.status(sw::fault) && outside_ms < 3000) {
    if (std::abs(b.unit.snapshot().following_error_nm) > 5'000'000) outside_ms += 2;
    b.tick();
  }
  ASSERT_TRUE(b.status(sw::fault));
  EXPECT_GE(outside_ms, 96);
  EXPECT_LE(outside_ms, 110);
  EXPECT_TRUE(b.status(sw::following_error));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::following_error);
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);  // safe within the same tick
  b.tick();
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);  // fault
  // The controller is off, so the cause is gone: the reset is accepted.
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::none);
  EXPECT_FALSE(b.status(sw::following_error));
}

TEST(PositioningUnit, FaultReactionStateIsVisibleForOneTick) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.axis.illegal_transitions = 5;
  b.tick();
  EXPECT_EQ(b.statusword() & 0x4F, 0x0F);  // fault reaction active
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  b.tick();
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::position_sensor);
}

TEST(PositioningUnit, FaultResetRefusedWhileIllegalTransitionsContinue) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.axis.illegal_transitions = 1;
  b.run_ms(10);
  ASSERT_EQ(b.statusword() & 0x4F, 0x08);
  b.axis.illegal_transitions = 2;  // the encoder keeps glitching
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);
  b.controlword(0x00);
  b.controlword(0x80);  // no new glitch during this tick: cause gone
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);
  // Re-enable works and the old count does not trip again.
  EXPECT_TRUE(b.enable());
}

TEST(PositioningUnit, FrozenSensorWhileDrivingHardIsASensorFault) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.axis.frozen_count = b.axis.quadrature_count();
  b.axis.freeze_count = true;  // the plant moves but the scale reads the same
  b.move(190'000'000);
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::fault); }, 2000));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::position_sensor);
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
}

TEST(PositioningUnit, FrozenDetectionHonoursItsTime) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.axis.frozen_count = b.axis.quadrature_count();
  b.axis.freeze_count = true;
  b.move(190'000'000);
  int hard_ms = 0;
  while (!b.status(sw::fault) && hard_ms < 2000) {
    b.tick();
    if (std::fabs(b.unit.snapshot().u) >= 0.5f) hard_ms += 2;
  }
  const int frozen_time_ms = b.unit.parameters().unit.frozen_time_ms;
  EXPECT_GE(hard_ms, frozen_time_ms - 4);
  EXPECT_LE(hard_ms, frozen_time_ms + 4);
}

TEST(PositioningUnit, SsiDeadLineIsASensorFault) {
  UnitBench<> b;
  UnitParameters<float> p = b.unit.parameters();
  p.unit.sensor = servopneu::fw::PositionSensorKind::absolute_ssi;
  ASSERT_TRUE(b.unit.set_parameters(p));
  ASSERT_TRUE(b.enable());
  EXPECT_NEAR(b.unit.snapshot().position_nm, 100'000'000, 1000);
  b.axis.ssi_dead = true;
  b.tick();
  b.tick();
  EXPECT_FALSE(b.status(sw::fault));  // two bad frames are tolerated (ssi_bad_frames_max)
  b.tick();
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::position_sensor);
  b.tick();
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);  // refused: still no frames
  b.axis.ssi_dead = false;
  b.controlword(0x00);
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);
}

TEST(PositioningUnit, SupplyPressureTooLow) {
  UnitBench<> b;
  b.axis.pressures = true;
  ASSERT_TRUE(b.enable());
  b.run_ms(1000);
  EXPECT_FALSE(b.status(sw::fault));
  EXPECT_NEAR(b.unit.snapshot().pa_meas_pa, 4e5, 300);
  b.axis.pa_pa = 1.2e5;
  b.axis.pb_pa = 1.1e5;
  b.run_ms(400);
  EXPECT_FALSE(b.status(sw::fault));
  EXPECT_TRUE(b.status(sw::warning));
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::fault); }, 200));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::supply_pressure_low);
}

TEST(PositioningUnit, SupplyMonitorWatchesTheHigherChamber) {
  // A long move as the real axis makes it: one chamber at supply, the other exhausted
  // to near atmosphere, each way in turn. Only a supply lost in both is a fault.
  UnitBench<> b;
  b.axis.pressures = true;
  b.axis.pa_pa = 5e5;
  b.axis.pb_pa = 1.05e5;
  ASSERT_TRUE(b.enable());
  b.move(190'000'000);
  b.run_ms(1500);
  EXPECT_FALSE(b.status(sw::fault));
  EXPECT_FALSE(b.status(sw::warning));
  b.axis.pa_pa = 1.05e5;
  b.axis.pb_pa = 5e5;
  b.move(10'000'000);
  b.run_ms(1500);
  EXPECT_FALSE(b.status(sw::fault));
  EXPECT_FALSE(b.status(sw::warning));
  EXPECT_NEAR(b.axis.x_m, 0.010, 30e-6);
  b.axis.pb_pa = 1.9e5;  // now both are below the 2 bar minimum
  ASSERT_TRUE(b.run_until([&] { return b.status(sw::fault); }, 600));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::supply_pressure_low);
}

TEST(PositioningUnit, WatchdogQuickStopsThenFaults) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.write(16, {50});
  b.move(190'000'000);
  // Requests every 10 ms keep it alive.
  for (int i = 0; i < 30; ++i) {
    std::uint16_t sw_reg = 0;
    ASSERT_EQ(read_input(b.unit, 0, 1, &sw_reg), ModbusException::none);
    b.run_ms(10);
  }
  EXPECT_EQ(state_of(b.statusword()), 0x27);
  // Silence: 50 ms after the last request the unit brakes under control (fault
  // reaction), then faults.
  std::uint16_t sw_reg = 0;
  read_input(b.unit, 0, 1, &sw_reg);
  int silent_ms = 0;
  while ((b.statusword() & 0x4F) != 0x0F && silent_ms < 200) {
    b.tick();
    silent_ms += 2;
  }
  EXPECT_GE(silent_ms, 48);
  EXPECT_LE(silent_ms, 56);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::communication_watchdog);
  EXPECT_NE(b.axis.last_code, kClosedCentreCode);  // still controlled while braking
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & 0x4F) == 0x08; }, 1000));
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);
}

TEST(PositioningUnit, ParameterWritesRefusedWhileEnabled) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  const std::uint16_t addr = parameter_named("max_velocity")->address;
  std::uint16_t before[2];
  ASSERT_EQ(read_holding(b.unit, addr, 2, before), ModbusException::none);
  EXPECT_EQ(b.write32(addr, 100'000), ModbusException::illegal_data_value);
  std::uint16_t after[2];
  read_holding(b.unit, addr, 2, after);
  EXPECT_EQ(before[0], after[0]);
  EXPECT_EQ(before[1], after[1]);
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 300'000u);
  // Persistence commands too.
  EXPECT_EQ(b.write(regs::kHoldingParamCommand, {1}), ModbusException::illegal_data_value);
  EXPECT_EQ(b.unit.parameter_command_status(), param_status::idle_ok);
  b.controlword(0x07);  // disable operation: switched on
  EXPECT_EQ(b.write32(addr, 100'000), ModbusException::none);
  EXPECT_EQ(b.unit.parameters().unit.max_velocity_um_s, 100'000u);
}

TEST(PositioningUnit, NanFromTheLawNeverReachesTheValve) {
  UnitBench<NanInjectingPid<float>> b;
  ASSERT_TRUE(b.enable());
  b.move(150'000'000);
  b.run_ms(50);
  b.unit.law().inject = true;
  const int writes = b.axis.dac_writes;
  b.tick();
  EXPECT_EQ(b.axis.dac_writes, writes + 1);
  EXPECT_EQ(b.axis.last_code, kClosedCentreCode);
  EXPECT_TRUE(b.status(sw::fault));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::internal_software);
  EXPECT_TRUE(std::isfinite(b.unit.snapshot().u));
}

TEST(PositioningUnit, CorruptStoredParametersRaiseParameterError) {
  UnitBench<> b;
  std::uint8_t blob[decltype(b)::Unit::kBlobSize];
  const std::size_t n = b.unit.save_parameter_blob(blob, sizeof blob);
  ASSERT_EQ(n, sizeof blob);
  blob[20] ^= 0x01;
  EXPECT_FALSE(b.unit.load_parameter_blob(blob, n));
  b.run_ms(10);
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::parameter_error);
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x08);  // the set is still not valid
  EXPECT_EQ(b.write(regs::kHoldingParamCommand, {3}), ModbusException::none);  // defaults
  b.controlword(0x00);
  b.controlword(0x80);
  EXPECT_EQ(b.statusword() & 0x4F, 0x40);
}

TEST(PositioningUnit, SnapshotCarriesEverySignalAndCounts) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.move(150'000'000);
  b.run_ms(100);
  const auto& s = b.unit.snapshot();
  EXPECT_GT(s.cycle, 50u);
  EXPECT_GT(s.y_d_m, 0.1f);
  EXPECT_GT(s.y_d_dot_m_s, 0.0f);
  EXPECT_NEAR(s.e_m, s.y_d_m - s.y_est_m, 1e-7);
  EXPECT_NEAR(s.e_dot_m_s, s.y_d_dot_m_s - s.v_est_m_s, 1e-6);
  EXPECT_GT(s.u, 0.0f);
  EXPECT_EQ(s.timing.last_period_us, 2000u);
  EXPECT_EQ(s.timing.missed_deadlines, 0u);
  // A late tick counts as a missed deadline and as jitter.
  b.axis.now_us += 3000;
  b.tick();
  EXPECT_EQ(b.unit.snapshot().timing.missed_deadlines, 1u);
  EXPECT_EQ(b.unit.snapshot().timing.max_abs_jitter_us, 3000u);
}

}  // namespace

namespace {

using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

TEST(PositioningUnit, QuickStopOptionStayReturnsToOperationEnabled) {
  UnitBench<> b;
  UnitParameters<float> p = b.unit.parameters();
  p.unit.quick_stop_option = QuickStopOption::ramp_then_stay;
  ASSERT_TRUE(b.unit.set_parameters(p));
  ASSERT_TRUE(b.enable());
  b.move(180'000'000);
  b.run_ms(100);
  b.controlword(0x02);
  ASSERT_TRUE(b.run_until([&] { return std::fabs(b.unit.snapshot().y_d_dot_m_s) == 0.0f; }, 500));
  b.run_ms(50);
  EXPECT_EQ(b.statusword() & 0x6F, 0x07);  // stays in quick stop active
  const double x_stop = b.axis.x_m;
  b.controlword(0x0F);  // transition 16
  EXPECT_EQ(b.statusword() & 0x6F, 0x27);
  b.run_ms(200);
  EXPECT_NEAR(b.axis.x_m, x_stop, 0.001);  // holds where it stopped, no jump to the old target
}

TEST(PositioningUnit, RequestsAnsweredWithAnExceptionDoNotFeedTheWatchdog) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.write(16, {20});
  std::uint16_t r[2];
  for (int i = 0; i < 20 && !b.status(sw::fault); ++i) {
    EXPECT_EQ(read_holding(b.unit, 40, 1, r), ModbusException::illegal_data_address);
    b.tick();
  }
  EXPECT_EQ(b.unit.snapshot().state == DriveState::fault_reaction_active ||
                b.unit.snapshot().state == DriveState::fault,
            true);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::communication_watchdog);
}

TEST(PositioningUnit, WatchdogOffByDefault) {
  UnitBench<> b;
  ASSERT_TRUE(b.enable());
  b.run_ms(2000);
  EXPECT_EQ(b.statusword() & 0x6F, 0x27);
}

}  // namespace
