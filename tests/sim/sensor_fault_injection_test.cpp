// The [faults] scenario keys: each injected fault must end in its documented code
// (docs/plc.md "Faults") with the safe valve command and the statusword fault bit in the
// very tick the code appears.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

constexpr std::uint16_t kStatusFault = 1u << 3;
constexpr double kClosedCentreV = 5.0;

struct FirstFault {
  bool found = false;
  double t_s = 0;
  std::uint16_t code = 0;
  double u = 0;
  double valve_v = 0;
  std::uint16_t statusword = 0;
};

FirstFault first_fault(const RunResult& run) {
  const auto code = run.trace.column("error_code");
  const auto t = run.trace.column("t_s");
  const auto u = run.trace.column("u");
  const auto volts = run.trace.column("valve_cmd_v");
  const auto status = run.trace.column("statusword");
  for (std::size_t i = 0; i < code.size(); ++i) {
    if (code[i] == 0) continue;
    return {true, t[i],     static_cast<std::uint16_t>(code[i]),
            u[i], volts[i], static_cast<std::uint16_t>(status[i])};
  }
  return {};
}

// The move of the default scenario starts at 0.1 s (100 -> 150 mm).
FirstFault run_with(std::vector<std::string> overrides) {
  overrides.push_back("run.duration_s=1.5");
  return first_fault(run_closed_loop(default_closed_loop_scenario(overrides)));
}

void expect_safe_state(const FirstFault& f, std::uint16_t code, double not_before_s,
                       double latest_s) {
  ASSERT_TRUE(f.found) << "no fault at all";
  EXPECT_EQ(f.code, code) << std::hex << "code 0x" << f.code << " instead of 0x" << code;
  EXPECT_GE(f.t_s, not_before_s);
  EXPECT_LE(f.t_s, latest_s);
  EXPECT_EQ(f.u, 0.0) << "the valve command of the fault tick is not the safe one";
  EXPECT_NEAR(f.valve_v, kClosedCentreV, 1e-3);
  EXPECT_NE(f.statusword & kStatusFault, 0) << "statusword 0x" << std::hex << f.statusword;
}

TEST(SensorFaultInjection, WithoutAFaultTheMoveRunsClean) {
  EXPECT_FALSE(run_with({}).found);
}

TEST(SensorFaultInjection, AStuckSsiDataLineFaultsWithinTheToleratedBadFrames) {
  // ssi_bad_frames_max = 2: the third all-ones frame in a row trips.
  expect_safe_state(
      run_with({"sensor.kind=absolute_ssi", "faults.sensor=stuck_line", "faults.at_s=0.2"}), 0x7305,
      0.2, 0.2 + 4 * 0.002);
}

TEST(SensorFaultInjection, AStuckQuadratureCableFaultsAsAPositionSensorFault) {
  // A/B forced high mid-move: an illegal edge, or a reading frozen while the valve drives.
  expect_safe_state(run_with({"faults.sensor=stuck_line", "faults.at_s=0.12"}), 0x7305, 0.12,
                    0.12 + 0.4);
}

TEST(SensorFaultInjection, AFrozenEncoderFaultsOnceTheValveDrivesHardForTheFrozenTime) {
  // The reading stops as a 50 mm step is issued. smc_classical saturates at 0.55, above
  // frozen_valve_threshold (0.5): frozen_time (300 ms) ends before the following error's
  // 500 ms.
  expect_safe_state(run_with({"controller.law=smc_classical", "demand.kind=step",
                              "faults.sensor=frozen", "faults.at_s=0.1"}),
                    0x7305, 0.1 + 0.3, 0.1 + 0.3 + 0.02);
}

TEST(SensorFaultInjection, AFrozenEncoderUnderAGentleLawFaultsAsAFollowingError) {
  // The default law (product_smc) never commands |u| >= 0.5: with the reading frozen its
  // command is bounded by the approach speed (k_s * 0.3 m/s / K_v, |u| 0.11 at most on
  // this move), so the frozen-reading monitor cannot call it; the piston runs on to the
  // end stop and the following-error check (20 mm, 500 ms) takes the unit to the safe
  // state.
  expect_safe_state(run_with({"demand.kind=step", "faults.sensor=frozen", "faults.at_s=0.1"}),
                    0x8611, 0.1 + 0.5 - 0.004, 0.1 + 0.5 + 0.02);
}

TEST(SensorFaultInjection, ALostSupplyFaultsWithTheSupplyPressureCode) {
  // supply_min_pressure 2 bar abs for supply_low_time 500 ms while driving (from 0.1 s);
  // the following-error check is off here, since it would see the stalled move first.
  expect_safe_state(run_with({"sensor.pressure_sensors=true", "faults.supply_loss_at_s=0.05",
                              "controller.following_error_window_mm=0"}),
                    0x3120, 0.1 + 0.5, 1.5);
}

TEST(SensorFaultInjection, ALostSupplyUnderFollowingErrorSupervisionFaultsSafelyToo) {
  const FirstFault f = run_with({"sensor.pressure_sensors=true", "faults.supply_loss_at_s=0.05"});
  expect_safe_state(f, f.code == 0x3120 ? 0x3120 : 0x8611, 0.1, 1.5);
}

TEST(SensorFaultInjection, OneMillimetreOfNoiseOnTheIncrementalEncoderFaults) {
  // Every edge of the noise is a legal quadrature edge: only the plausibility check
  // (implied acceleration beyond 500 m/s^2, a run of ticks) sees it.
  expect_safe_state(run_with({"faults.sensor=noise_burst", "faults.at_s=0.3",
                              "faults.noise_m=0.001", "faults.duration_s=0.2"}),
                    0x7305, 0.3, 0.3 + 0.05);
}

TEST(SensorFaultInjection, OneMillimetreOfNoiseOnTheSsiTransducerFaults) {
  expect_safe_state(run_with({"sensor.kind=absolute_ssi", "faults.sensor=noise_burst",
                              "faults.at_s=0.3", "faults.noise_m=0.001"}),
                    0x7305, 0.3, 0.3 + 0.2);
}

TEST(SensorFaultInjection, TenMicrometresOfNoiseIsNotAFault) {
  EXPECT_FALSE(
      run_with({"faults.sensor=noise_burst", "faults.at_s=0.0", "faults.noise_m=10e-6"}).found);
}

TEST(SensorFaultInjection, AFaultWindowThatClosesBeforeTheMoveLeavesNoFault) {
  // Frozen while the unit holds still: nothing drives, nothing to see.
  EXPECT_FALSE(
      run_with({"faults.sensor=frozen", "faults.at_s=0.0", "faults.duration_s=0.05"}).found);
}

TEST(SensorFaultInjection, FaultTimingKeysWithoutAFaultAreRefused) {
  EXPECT_ANY_THROW(default_closed_loop_scenario({"faults.at_s=0.2"}));
  EXPECT_ANY_THROW(default_closed_loop_scenario({"faults.sensor=frozen", "faults.noise_m=0.001"}));
}

}  // namespace
}  // namespace servopneu::sim
