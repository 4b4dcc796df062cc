// Following-error supervision is on in every run unless a scenario turns it off: the
// firmware's defaults (0x6065 20 mm, 0x6066 500 ms, docs/plc.md) are what a scenario
// without those keys gets. The case that showed it off: a vertical axis carrying 50 kg,
// which the valve cannot hold, slid to the bottom end stop in Operation enabled without a
// fault until the frozen-sensor monitor called it a sensor fault.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

TEST(FollowingErrorDefault, AScenarioWithoutTheKeysSupervisesAsTheFirmwareDoes) {
  const Scenario s = default_closed_loop_scenario({});
  const fw::unit::PlcObjects firmware{};
  EXPECT_NEAR(s.controller.following_error_window_m * 1e9, firmware.following_error_window_nm, 0.5);
  EXPECT_NEAR(s.controller.following_error_timeout_s * 1e3, firmware.following_error_timeout_ms,
              1e-9);
}

TEST(FollowingErrorDefault, AnOverloadedVerticalAxisFaultsWithAFollowingError) {
  const Scenario s = default_closed_loop_scenario(
      {"axis.inclination_deg=90", "axis.payload_kg=50", "run.duration_s=3"});
  const RunResult run = run_closed_loop(s);
  const auto code = run.summary["unit"]["error_code"].get<std::uint16_t>();
  EXPECT_EQ(code, 0x8611) << "error code 0x" << std::hex << code
                          << ": the slide to the end stop was not caught as a following error";
  // The fault comes from the following-error monitor, not the sensor monitor later on.
  const auto err = run.trace.column("error_code");
  const auto t = run.trace.column("t_s");
  std::size_t first = 0;
  while (first < err.size() && err[first] == 0) ++first;
  ASSERT_LT(first, err.size());
  EXPECT_EQ(static_cast<std::uint16_t>(err[first]), 0x8611)
      << "first fault at " << t[first] << " s";
}

}  // namespace
}  // namespace servopneu::sim
