// Force mode (mode -3) on the twin, through the register map as a PLC drives it: the unit
// approaches a position, then holds a force from the chamber pressures (the force loop of
// firmware/control/force_control.hpp) pressing against a spring, against the cylinder's
// end stop, and into nothing (the workpiece missing: fault 0xFF20 within the permitted
// stroke), and refuses to press on an axis without pressure sensors (fault 0xFF21) or with
// a force beyond the supply's reach (0xFF22).
// The figures the tests judge are printed (force error, ramp, settle time, stroke).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/control/force_control.hpp"
#include "firmware/unit/plc/register_map.hpp"
#include "sim/loop_step.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

namespace unit = fw::unit;
using unit::ModbusException;

std::uint16_t param(const char* name) {
  const auto* d = unit::parameter_named<float>(name);
  EXPECT_NE(d, nullptr) << name;
  return d != nullptr ? d->address : 0;
}

struct TwinBench {
  Scenario scenario;
  plant::AxisModel axis;
  TwinHal hal;
  SimUnit unit;
  LoopStep step;
  double time_s = 0;

  explicit TwinBench(const std::vector<std::string>& overrides)
      : scenario(default_closed_loop_scenario(overrides)),
        axis(scenario.axis),
        hal(scenario.axis),
        step(unit, hal, axis, scenario.run.period_s, 0.0) {
    axis.reset_at_rest(scenario.demand.from_m);
    hal.power_up(axis);
    configure_unit(scenario, unit);
  }

  void tick() {
    step([](SimUnit&) {}, [](SimUnit&) {});
    time_s += scenario.run.period_s;
  }
  template <typename Each>
  void run_s(double s, Each&& each) {
    const int n = static_cast<int>(std::lround(s / scenario.run.period_s));
    for (int i = 0; i < n; ++i) {
      tick();
      each();
    }
  }
  void run_s(double s) {
    run_s(s, [] {});
  }
  template <typename Pred>
  bool run_until(Pred pred, double max_s) {
    const int n = static_cast<int>(std::lround(max_s / scenario.run.period_s));
    for (int i = 0; i < n; ++i) {
      tick();
      if (pred()) return true;
    }
    return false;
  }

  ModbusException write(std::uint16_t addr, std::vector<std::uint16_t> v) {
    return unit::write_holding(unit, addr, static_cast<std::uint16_t>(v.size()), v.data());
  }
  ModbusException write32(std::uint16_t addr, std::int32_t value) {
    const auto u = static_cast<std::uint32_t>(value);
    return write(addr, {static_cast<std::uint16_t>(u >> 16), static_cast<std::uint16_t>(u)});
  }
  ModbusException writef(const char* name, float value) {
    return write32(param(name), static_cast<std::int32_t>(std::bit_cast<std::uint32_t>(value)));
  }
  void controlword(std::uint16_t cw) {
    EXPECT_EQ(write(0, {cw}), ModbusException::none);
    tick();
  }
  std::uint16_t statusword() const { return unit.snapshot().statusword; }
  std::uint16_t error_code() const {
    return static_cast<std::uint16_t>(unit.snapshot().error_code);
  }
  // The actual force as the PLC reads it (input 234, f32).
  float force_input() {
    std::uint16_t r[2] = {};
    EXPECT_EQ(unit::read_input(unit, 234, 2, r), ModbusException::none);
    return std::bit_cast<float>((std::uint32_t{r[0]} << 16) | r[1]);
  }
  // Bit 7's rising edge (from controlword 0): the latched fault resets.
  void fault_reset() {
    controlword(0x00);
    controlword(0x80);
  }
  bool enable() {
    run_s(0.05);
    controlword(0x06);
    controlword(0x0F);
    run_s(0.01);
    return (statusword() & 0x6F) == 0x27;
  }
  // Mode -3, the approach target in holding 2, bit 4 up (bit 12 acknowledges), bit 4 down.
  void start_press(std::int32_t approach_nm) {
    EXPECT_EQ(write(1, {static_cast<std::uint16_t>(-3 & 0xFFFF)}), ModbusException::none);
    EXPECT_EQ(write32(2, approach_nm), ModbusException::none);
    controlword(0x1F);
    controlword(0x0F);
  }
};

constexpr std::uint16_t kReached = 1u << 10;
constexpr std::uint16_t kAck = 1u << 12;
constexpr std::uint16_t kForceActive = 1u << 14;
constexpr std::uint16_t kFault = 1u << 3;

std::vector<std::string> with_pressures(std::vector<std::string> extra) {
  extra.insert(extra.begin(), {"sensor.pressure_sensors=true", "demand.from_mm=100.0"});
  return extra;
}

// Pressing against a spring of 20 N/mm whose force is 0 at the approach position (80 mm):
// 200 N at 1000 N/s. The force follows its ramp within 8 N, is reached (4 N window) within
// 0.35 s of the press's start and held within 2.5 N;
// the spring is then compressed by what the force minus the seal friction pushes it.
TEST(ForceModeTwin, PressingAgainstASpringSettlesAtTheSetForce) {
  TwinBench b(with_pressures({"axis.spring_n_per_m=20000", "axis.spring_rest_position_m=0.08"}));
  ASSERT_EQ(b.writef("force.target", 200.0f), ModbusException::none);
  ASSERT_EQ(b.writef("force.ramp", 1000.0f), ModbusException::none);
  ASSERT_EQ(b.writef("force.window", 4.0f), ModbusException::none);
  ASSERT_EQ(b.write32(param("force.stroke"), 30'000'000), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.controlword(0x0F);
  b.start_press(80'000'000);
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kForceActive) != 0; }, 5.0))
      << "the approach never ended, statusword " << b.statusword();
  const double press_start_s = b.time_s;
  const double x_start = b.axis.state().x_m;
  EXPECT_NEAR(x_start, 0.080, 0.5e-3);
  // The ramp: the force set value climbs at 1000 N/s; the force follows within 8 N.
  double worst_ramp_lag_n = 0;
  double reference_at_100ms = 0;
  const double reference_at_start = b.unit.snapshot().force_reference_n;
  b.run_s(0.2, [&] {
    const auto& s = b.unit.snapshot();
    worst_ramp_lag_n = std::fmax(worst_ramp_lag_n, std::fabs(s.force_reference_n - s.force_n));
    if (reference_at_100ms == 0 && b.time_s - press_start_s >= 0.1)
      reference_at_100ms = s.force_reference_n;
  });
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kReached) != 0; }, 3.0))
      << "force never reached: " << b.unit.snapshot().force_n << " N";
  const double settle_s = b.time_s - press_start_s;
  // Held: the error over one second.
  double worst_hold_n = 0;
  double sum_n = 0;
  int n = 0;
  b.run_s(1.0, [&] {
    const double f = b.unit.snapshot().force_n;
    worst_hold_n = std::fmax(worst_hold_n, std::fabs(f - 200.0));
    sum_n += f;
    ++n;
  });
  const double mean_n = sum_n / n;
  const double x_end = b.axis.state().x_m;
  std::printf(
      "# spring: ramp set value at 100 ms %.1f N (ramp %.0f N/s), worst ramp lag %.2f N, force "
      "reached %.3f s after the press began, held mean %.2f N, worst |F - 200| %.2f N, "
      "compression %.2f mm, input 234 %.2f N\n",
      reference_at_100ms, (reference_at_100ms - reference_at_start) / 0.1, worst_ramp_lag_n,
      settle_s, mean_n, worst_hold_n, (x_end - x_start) * 1e3, b.force_input());
  EXPECT_LT(worst_ramp_lag_n, 8.0);
  EXPECT_LT(settle_s, 0.35);
  EXPECT_NEAR(mean_n, 200.0, 1.0);
  EXPECT_LT(worst_hold_n, 2.5);
  EXPECT_NEAR(b.force_input(), b.unit.snapshot().force_n, 1e-3);
  // 200 N against 20 N/mm, less the seal friction the spring does not see: 8-10 mm.
  EXPECT_GT(x_end - x_start, 7.0e-3);
  EXPECT_LT(x_end - x_start, 10.5e-3);
  EXPECT_EQ(b.statusword() & (kReached | kForceActive | kFault), kReached | kForceActive);
  EXPECT_EQ(b.unit.snapshot().force_status, 3);  // holding
  EXPECT_EQ(b.error_code(), 0);
}

// Pressing against the cylinder's extended end stop (200 mm) from an approach at 195 mm:
// the piston travels the 5 mm to the stop, then 250 N builds there (the most this axis can
// push at 6 bar is 6e5 Pa * A_A = 294.5 N).
TEST(ForceModeTwin, PressingAgainstTheEndStopHoldsTheForce) {
  TwinBench b(with_pressures({}));
  ASSERT_EQ(b.writef("force.target", 250.0f), ModbusException::none);
  ASSERT_EQ(b.writef("force.ramp", 2000.0f), ModbusException::none);
  ASSERT_EQ(b.write32(param("soft_limit_max"), 199'000'000), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.start_press(195'000'000);
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kForceActive) != 0; }, 5.0));
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kReached) != 0; }, 3.0))
      << "force never reached: " << b.unit.snapshot().force_n << " N";
  double worst_hold_n = 0;
  b.run_s(0.5, [&] {
    worst_hold_n = std::fmax(worst_hold_n, std::fabs(b.unit.snapshot().force_n - 250.0));
  });
  std::printf("# end stop: at %.3f mm, worst |F - 250| %.2f N over 0.5 s\n",
              b.axis.state().x_m * 1e3, worst_hold_n);
  EXPECT_GT(b.axis.state().x_m, 0.1995);  // against the stop
  EXPECT_LT(worst_hold_n, 4.0);
  EXPECT_EQ(b.error_code(), 0);
}

// No workpiece: the force accelerates the piston into free travel; beyond the permitted
// stroke (15 mm) the unit stops with fault 0xFF20, well before the cylinder's end.
TEST(ForceModeTwin, AMissingWorkpieceFaultsWithinThePermittedStroke) {
  TwinBench b(with_pressures({}));
  ASSERT_EQ(b.writef("force.target", 150.0f), ModbusException::none);
  ASSERT_EQ(b.writef("force.ramp", 1000.0f), ModbusException::none);
  ASSERT_EQ(b.write32(param("force.stroke"), 15'000'000), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.start_press(80'000'000);
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kForceActive) != 0; }, 5.0));
  const double x_start = b.axis.state().x_m;
  double v_max_m_s = 0;
  ASSERT_TRUE(b.run_until(
      [&] {
        v_max_m_s = std::fmax(v_max_m_s, std::fabs(b.axis.state().v_m_s));
        return (b.statusword() & kFault) != 0;
      },
      3.0))
      << "no fault, at " << b.axis.state().x_m * 1e3 << " mm";
  const double stroke_at_fault = b.unit.snapshot().force_stroke_nm * 1e-9;
  // The check runs once per tick on the measured position: the stroke it trips at may
  // exceed the permitted one by the travel of the tick it is seen in and of the computation
  // delay before (two ticks at the free travel's top speed), plus one encoder count.
  const double late_m = 2 * 0.002 * v_max_m_s + 10e-6;
  EXPECT_EQ(b.error_code(), 0xFF20);
  EXPECT_STREQ(unit::error_text(unit::ErrorCode::force_stroke_exceeded),
               "force mode: permitted stroke exceeded (workpiece missing?)");
  EXPECT_EQ(b.unit.snapshot().force_status, 5);
  double x_max = b.axis.state().x_m;
  b.run_s(1.0, [&] { x_max = std::fmax(x_max, b.axis.state().x_m); });
  std::printf(
      "# missing workpiece: fault at a stroke of %.3f mm (permitted 15 mm, + %.3f mm for two "
      "ticks' travel), the piston stopped %.2f mm from the press's start\n",
      stroke_at_fault * 1e3, late_m * 1e3, (x_max - x_start) * 1e3);
  EXPECT_GT(stroke_at_fault, 0.015);
  EXPECT_LT(stroke_at_fault, 0.015 + late_m) << "late by more than two ticks' travel";
  EXPECT_LT(x_max - x_start, 0.030);  // stopped: the closed centre's trapped air brakes it
  EXPECT_LT(std::fabs(b.axis.state().v_m_s), 0.01);
}

// An axis without pressure sensors: bit 4 in mode -3 faults with 0xFF21, nothing moves.
TEST(ForceModeTwin, WithoutPressureSensorsAPressIsRefused) {
  TwinBench b({"sensor.pressure_sensors=false", "demand.from_mm=100.0"});
  ASSERT_TRUE(b.enable());
  const double x0 = b.axis.state().x_m;
  b.start_press(80'000'000);
  b.run_s(0.5);
  EXPECT_NE(b.statusword() & kFault, 0);
  EXPECT_EQ(b.error_code(), 0xFF21);
  EXPECT_EQ(b.unit.snapshot().force_status, 6);
  EXPECT_LT(std::fabs(b.axis.state().x_m - x0), 0.2e-3);
  EXPECT_EQ(b.force_input(), 0.0f);
  // The fault resets; position modes still run.
  b.fault_reset();
  b.run_s(0.02);
  EXPECT_EQ(b.statusword() & kFault, 0);
}

// A force the supply cannot give: (supply - atmosphere) times the pressing side's area from
// the axis model bounds it (dsnu25 at the scenario's supply: cap side 491 mm^2, rod side
// 412 mm^2). Beyond it bit 4 faults with 0xFF22 and nothing moves; the other direction's
// bound is the rod side's.
TEST(ForceModeTwin, AForceBeyondTheSupplysReachIsRefused) {
  TwinBench b(with_pressures({}));
  const auto& model = b.unit.parameters().axis_model.model;
  const float push_n = fw::control::reachable_force_n(model, true);
  const float pull_n = fw::control::reachable_force_n(model, false);
  std::printf("# reach at %.2f bar: push %.1f N, pull %.1f N\n",
              (model.supply_pa - model.atmospheric_pa) * 1e-5, push_n, pull_n);
  EXPECT_GT(push_n, pull_n);
  ASSERT_EQ(b.writef("force.target", push_n + 5.0f), ModbusException::none);
  ASSERT_TRUE(b.enable());
  const double x0 = b.axis.state().x_m;
  b.start_press(80'000'000);
  b.run_s(0.5);
  EXPECT_NE(b.statusword() & kFault, 0);
  EXPECT_EQ(b.error_code(), 0xFF22);
  EXPECT_STREQ(unit::error_text(unit::ErrorCode::force_out_of_reach),
               "force mode refused: the force is beyond what the supply can give");
  EXPECT_EQ(b.unit.snapshot().force_status, 6);
  EXPECT_LT(std::fabs(b.axis.state().x_m - x0), 0.2e-3);
  // Pulling, the rod side's smaller area bounds it: a force between the two bounds is
  // refused that way and accepted pushing.
  b.fault_reset();
  ASSERT_EQ(b.writef("force.target", -(pull_n + push_n) / 2), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.start_press(80'000'000);
  b.run_s(0.1);
  EXPECT_EQ(b.error_code(), 0xFF22);
  b.fault_reset();
  ASSERT_EQ(b.writef("force.target", (pull_n + push_n) / 2), ModbusException::none);
  ASSERT_TRUE(b.enable());
  b.start_press(80'000'000);
  ASSERT_TRUE(b.run_until([&] { return (b.statusword() & kForceActive) != 0; }, 5.0));
  EXPECT_EQ(b.error_code(), 0);
}

// A force record in a chain (mode -2): record 1 approaches 80 mm and presses 150 N into
// the spring; force reached is its "motion complete", so after its dwell record 2 retracts
// to 75 mm (the spring, 0 N at 80 mm, then pulls with 100 N) and the chain ends there.
TEST(ForceModeTwin, AForceRecordPressesThenTheChainRetracts) {
  TwinBench b(with_pressures({"axis.spring_n_per_m=20000", "axis.spring_rest_position_m=0.08"}));
  const auto field = [](int record, const char* name) {
    return param(("record." + std::to_string(record) + "." + name).c_str());
  };
  ASSERT_EQ(b.write32(field(1, "target"), 80'000'000), ModbusException::none);
  ASSERT_EQ(b.write32(field(1, "mode"), 1), ModbusException::none);
  ASSERT_EQ(b.write32(field(1, "force"), 150), ModbusException::none);
  ASSERT_EQ(b.write32(field(1, "dwell"), 200), ModbusException::none);
  ASSERT_EQ(b.write32(field(1, "next"), 2), ModbusException::none);
  ASSERT_EQ(b.write32(field(2, "target"), 75'000'000), ModbusException::none);
  ASSERT_TRUE(b.enable());
  ASSERT_EQ(b.write(1, {static_cast<std::uint16_t>(-2 & 0xFFFF)}), ModbusException::none);
  ASSERT_EQ(b.write(17, {1}), ModbusException::none);
  b.controlword(0x1F);
  b.controlword(0x0F);
  double best_force_n = 0;
  bool pressed = false;
  ASSERT_TRUE(b.run_until(
      [&] {
        const auto& s = b.unit.snapshot();
        if (s.force_status == 3 && b.unit.force().reached()) {
          pressed = true;
          best_force_n = s.force_n;
        }
        return pressed && (b.statusword() & kReached) != 0 && (b.statusword() & kAck) == 0 &&
               b.unit.records().status() == unit::RecordStatus::done;
      },
      10.0))
      << "chain not done, statusword " << b.statusword();
  EXPECT_TRUE(pressed);
  EXPECT_NEAR(best_force_n, 150.0, 5.0);
  EXPECT_NEAR(b.axis.state().x_m, 0.075, 0.1e-3);
  EXPECT_EQ(b.statusword() & kForceActive, 0);
  EXPECT_EQ(b.error_code(), 0);
}

// The acknowledge bit follows bit 4 (as in the other modes).
TEST(ForceModeTwin, BitTwelveAcknowledgesTheStart) {
  TwinBench b(with_pressures({"axis.spring_n_per_m=20000", "axis.spring_rest_position_m=0.1"}));
  ASSERT_TRUE(b.enable());
  EXPECT_EQ(b.write(1, {static_cast<std::uint16_t>(-3 & 0xFFFF)}), ModbusException::none);
  b.write32(2, 100'000'000);
  b.controlword(0x1F);
  EXPECT_NE(b.statusword() & kAck, 0);
  b.controlword(0x0F);
  EXPECT_EQ(b.statusword() & kAck, 0);
}

}  // namespace
}  // namespace servopneu::sim
