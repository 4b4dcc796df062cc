// The one control period the offline closed loop and the real-time twin share: the PLC's
// objects before the tick, the hook after it, and the valve command that reaches the valve
// only after the computation delay.
#include "sim/loop_step.hpp"

#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/unit/plc/cia402.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

struct Bench {
  Scenario scenario = default_closed_loop_scenario({});
  plant::AxisModel axis{scenario.axis};
  TwinHal hal{scenario.axis};
  SimUnit unit;
  Bench() {
    axis.reset_at_rest(scenario.demand.from_m);
    hal.power_up(axis);
    configure_unit(scenario, unit);
  }
};

// A reference axis integrated by hand, as the step is meant to.
plant::AxisModel at_rest(const Scenario& scenario) {
  plant::AxisModel axis(scenario.axis);
  axis.reset_at_rest(scenario.demand.from_m);
  return axis;
}

plant::ActuatorCommand valve_at(std::uint16_t dac_code, const plant::AxisParams& params) {
  TwinHal hal(params);
  hal.write_valve_dac(dac_code);
  return hal.actuator_command();
}

void expect_same_state(const plant::AxisModel& a, const plant::AxisModel& b) {
  EXPECT_EQ(a.state().time_s, b.state().time_s);
  EXPECT_EQ(a.state().x_m, b.state().x_m);
  EXPECT_EQ(a.state().spool, b.state().spool);
  EXPECT_EQ(a.state().pa_pa, b.state().pa_pa);
  EXPECT_EQ(a.state().pb_pa, b.state().pb_pa);
}

TEST(LoopStep, TheNewValveCommandReachesTheValveAfterTheComputationDelay) {
  Bench b;
  const double period_s = b.scenario.run.period_s;
  const double delay_s = 0.6 * period_s;
  LoopStep step(b.unit, b.hal, b.axis, period_s, delay_s);
  const plant::ActuatorCommand held = b.hal.actuator_command();  // the closed centre
  // after_tick stands in for a unit that commands the valve open this period, closed the next.
  constexpr std::uint16_t kOpen = 60000;
  constexpr std::uint16_t kClosed = 32768;
  step([](SimUnit&) {}, [&](SimUnit&) { b.hal.write_valve_dac(kOpen); });
  step([](SimUnit&) {}, [&](SimUnit&) { b.hal.write_valve_dac(kClosed); });

  plant::AxisModel reference = at_rest(b.scenario);
  reference.advance(delay_s, held);
  reference.advance(period_s - delay_s, valve_at(kOpen, b.scenario.axis));
  reference.advance(delay_s, valve_at(kOpen, b.scenario.axis));
  reference.advance(period_s - delay_s, valve_at(kClosed, b.scenario.axis));
  expect_same_state(b.axis, reference);

  // And the delay matters: without it the valve opens a whole period earlier.
  plant::AxisModel undelayed = at_rest(b.scenario);
  undelayed.advance(period_s, valve_at(kOpen, b.scenario.axis));
  undelayed.advance(period_s, valve_at(kClosed, b.scenario.axis));
  EXPECT_NE(b.axis.state().pa_pa, undelayed.state().pa_pa);
}

TEST(LoopStep, NoDelayAppliesTheCommandForTheWholePeriod) {
  Bench b;
  const double period_s = b.scenario.run.period_s;
  LoopStep step(b.unit, b.hal, b.axis, period_s, 0.0);
  step([](SimUnit&) {}, [&](SimUnit&) { b.hal.write_valve_dac(60000); });
  plant::AxisModel reference = at_rest(b.scenario);
  reference.advance(period_s, valve_at(60000, b.scenario.axis));
  expect_same_state(b.axis, reference);
}

TEST(LoopStep, ADelayBeyondThePeriodIsOnePeriod) {
  Bench b;
  LoopStep step(b.unit, b.hal, b.axis, b.scenario.run.period_s, 5 * b.scenario.run.period_s);
  EXPECT_EQ(step.computation_delay_s(), b.scenario.run.period_s);
}

TEST(LoopStep, ThePlcObjectsComeInBeforeTheTickAndTheHookSeesItsOutputs) {
  Bench b;
  LoopStep step(b.unit, b.hal, b.axis, b.scenario.run.period_s, 0.0);
  std::uint32_t cycle_before = 99, cycle_after = 99;
  constexpr std::uint16_t kShutdown = fw::unit::cw::enable_voltage | fw::unit::cw::quick_stop_n;
  std::uint16_t controlword_ticked = 0;
  step(
      [&](SimUnit& u) {
        cycle_before = u.snapshot().cycle;
        fw::unit::PlcObjects objects = u.plc();
        objects.controlword = kShutdown;
        u.set_plc(objects);
      },
      [&](SimUnit& u) {
        cycle_after = u.snapshot().cycle;
        controlword_ticked = u.plc().controlword;
      });
  EXPECT_EQ(cycle_after, cycle_before + 1);
  EXPECT_EQ(controlword_ticked, kShutdown);
  EXPECT_DOUBLE_EQ(b.axis.state().time_s, b.scenario.run.period_s);
}

// The real-time twin's step: a tick that starts late (here 2.5 periods after the one
// before, the host having skipped a period) finds the twin already at its instant, and the
// command of the tick before reached the valve after the computation delay, not before.
TEST(LoopStep, TickAtMovesTheTwinToTheTicksInstantBeforeTheUnitReads) {
  Bench b;
  const double period_s = b.scenario.run.period_s;
  const double delay_s = 0.6 * period_s;
  LoopStep step(b.unit, b.hal, b.axis, period_s, delay_s);
  const plant::ActuatorCommand held = b.hal.actuator_command();
  constexpr std::uint16_t kOpen = 60000;
  const double late_tick_s = 2.5 * period_s;
  step.tick_at(
      0.0, [](SimUnit&) {}, [&](SimUnit&) { b.hal.write_valve_dac(kOpen); });
  EXPECT_EQ(b.axis.state().time_s, 0.0);  // nothing moves before the next tick's instant
  double twin_time_at_tick_s = -1;
  step.tick_at(
      late_tick_s, [&](SimUnit&) { twin_time_at_tick_s = b.axis.state().time_s; }, [](SimUnit&) {});
  EXPECT_DOUBLE_EQ(twin_time_at_tick_s, late_tick_s);

  // By hand: the closed centre until the delay, then open, at most a period per advance.
  plant::AxisModel reference = at_rest(b.scenario);
  reference.advance(delay_s, held);
  const plant::ActuatorCommand open = valve_at(kOpen, b.scenario.axis);
  reference.advance(period_s, open);
  reference.advance(late_tick_s - delay_s - period_s, open);
  expect_same_state(b.axis, reference);
  EXPECT_GT(b.axis.state().x_m, at_rest(b.scenario).state().x_m + 1e-7);  // it moved
}

}  // namespace
}  // namespace servopneu::sim
