// The CiA 402 master (firmware/unit/plc/cia402_master.hpp) against the real positioning
// unit on the test bench: the controlword sequences it writes, tick by tick, and the
// states and handshakes the unit answers with.
#include "firmware/unit/plc/cia402_master.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "tests/firmware/unit_test_bench.hpp"

namespace servopneu::test {
namespace {

using fw::unit::Cia402Master;
using fw::unit::decode_drive_state;
using fw::unit::DriveState;
using fw::unit::MasterProgress;
using fw::unit::MasterSetPoint;
using fw::unit::PlcObjects;
namespace cw = fw::unit::cw;
namespace sw = fw::unit::sw;
namespace cmd = fw::unit::cw_command;

// Steps `step` once per tick as a PLC would: the unit's last statusword in, the objects out,
// then the tick. Records each new controlword; returns the last progress.
template <typename Step>
MasterProgress run(UnitBench<>& b, Step step, std::vector<std::uint16_t>* controlwords = nullptr,
                   int max_ticks = 50) {
  MasterProgress progress = MasterProgress::busy;
  for (int i = 0; i < max_ticks && progress == MasterProgress::busy; ++i) {
    PlcObjects plc = b.unit.plc();
    progress = step(b.statusword(), plc);
    if (controlwords && (controlwords->empty() || controlwords->back() != plc.controlword))
      controlwords->push_back(plc.controlword);
    b.unit.set_plc(plc);
    b.tick();
  }
  return progress;
}

DriveState state_of(const UnitBench<>& b) {
  return decode_drive_state(b.statusword());
}

bool enable(UnitBench<>& b) {
  b.run_ms(10);  // power up: Not ready -> Switch on disabled
  Cia402Master master;
  return run(b, [&](std::uint16_t s, PlcObjects& p) { return master.enable(s, p); }) ==
         MasterProgress::done;
}

TEST(Cia402Master, DecodesTheStateEveryStatuswordShows) {
  constexpr DriveState kStates[] = {
      DriveState::not_ready_to_switch_on, DriveState::switch_on_disabled,
      DriveState::ready_to_switch_on,     DriveState::switched_on,
      DriveState::operation_enabled,      DriveState::quick_stop_active,
      DriveState::fault_reaction_active,  DriveState::fault};
  for (const DriveState state : kStates) {
    const std::uint16_t bits = fw::unit::state_bits(state);
    EXPECT_EQ(decode_drive_state(bits), state) << int(state);
    // The bits beside the state (warning, remote, target reached, acknowledge, ...) do not count.
    const std::uint16_t others = sw::warning | sw::remote | sw::target_reached |
                                 sw::internal_limit_active | sw::set_point_acknowledge |
                                 sw::following_error | sw::voltage_enabled;
    EXPECT_EQ(decode_drive_state(bits | others), state) << int(state);
  }
  // The standard's table, as a PLC programmer reads it.
  EXPECT_EQ(decode_drive_state(0x0040), DriveState::switch_on_disabled);
  EXPECT_EQ(decode_drive_state(0x0021), DriveState::ready_to_switch_on);
  EXPECT_EQ(decode_drive_state(0x0023), DriveState::switched_on);
  EXPECT_EQ(decode_drive_state(0x0027), DriveState::operation_enabled);
  EXPECT_EQ(decode_drive_state(0x0007), DriveState::quick_stop_active);
  EXPECT_EQ(decode_drive_state(0x000F), DriveState::fault_reaction_active);
  EXPECT_EQ(decode_drive_state(0x0008), DriveState::fault);
}

TEST(Cia402Master, EnablesFromSwitchOnDisabledOneTransitionPerTick) {
  UnitBench<> b;
  b.run_ms(10);
  ASSERT_EQ(state_of(b), DriveState::switch_on_disabled);
  Cia402Master master;
  std::vector<std::uint16_t> controlwords;
  const auto progress = run(
      b, [&](std::uint16_t s, PlcObjects& p) { return master.enable(s, p); }, &controlwords);
  EXPECT_EQ(progress, MasterProgress::done);
  EXPECT_EQ(state_of(b), DriveState::operation_enabled);
  const std::vector<std::uint16_t> expected{cmd::shutdown, cmd::switch_on, cmd::enable_operation};
  EXPECT_EQ(controlwords, expected);
  EXPECT_EQ(expected, (std::vector<std::uint16_t>{0x06, 0x07, 0x0F}));  // the standard's words
}

TEST(Cia402Master, RefusesToEnableInFault) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  b.axis.illegal_transitions = 1;  // a position sensor fault
  b.run_ms(10);
  ASSERT_EQ(state_of(b), DriveState::fault);
  Cia402Master master;
  PlcObjects plc = b.unit.plc();
  const std::uint16_t before = plc.controlword;
  EXPECT_EQ(master.enable(b.statusword(), plc), MasterProgress::refused);
  EXPECT_EQ(plc.controlword, before);
}

TEST(Cia402Master, MovesWithTheSetPointHandshake) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  Cia402Master master;
  MasterSetPoint target;
  target.target_position_nm = 120'000'000;
  std::vector<std::uint16_t> controlwords;
  std::vector<bool> acknowledged_seen;
  const auto progress = run(
      b,
      [&](std::uint16_t s, PlcObjects& p) {
        acknowledged_seen.push_back((s & sw::set_point_acknowledge) != 0);
        return master.move(s, target, p);
      },
      &controlwords);
  ASSERT_EQ(progress, MasterProgress::done);
  // Bit 4 up with "change set immediately", held until bit 12 answered, then down.
  const std::vector<std::uint16_t> expected{
      cmd::enable_operation | cw::new_set_point | cw::change_set_immediately,
      cmd::enable_operation};
  EXPECT_EQ(controlwords, expected);
  ASSERT_GE(acknowledged_seen.size(), 2u);
  EXPECT_FALSE(acknowledged_seen.front());  // issued while bit 12 was low
  EXPECT_TRUE(acknowledged_seen.back());    // done on the acknowledge
  EXPECT_EQ(b.unit.plc().target_position_nm, 120'000'000);
  EXPECT_EQ(b.unit.snapshot().target_nm, 120'000'000);
  EXPECT_TRUE(b.run_until([&] { return b.status(sw::target_reached); }, 3000));
}

TEST(Cia402Master, ANewSetPointWaitsForTheLastAcknowledgeToGo) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  Cia402Master master;
  MasterSetPoint first;
  first.target_position_nm = 110'000'000;
  ASSERT_EQ(run(b, [&](std::uint16_t s, PlcObjects& p) { return master.move(s, first, p); }),
            MasterProgress::done);
  // A statusword that still shows bit 12: the next set-point keeps bit 4 low and waits.
  MasterSetPoint second;
  second.target_position_nm = 90'000'000;
  second.relative = true;
  PlcObjects plc = b.unit.plc();
  EXPECT_EQ(master.move(b.statusword() | sw::set_point_acknowledge, second, plc),
            MasterProgress::busy);
  EXPECT_FALSE(master.awaiting_acknowledge());
  EXPECT_EQ(plc.controlword & cw::new_set_point, 0);
  EXPECT_EQ(plc.target_position_nm, 110'000'000);
  // Once bit 12 is low, it goes out relative, with bit 6.
  ASSERT_FALSE(b.status(sw::set_point_acknowledge));
  EXPECT_EQ(master.move(b.statusword(), second, plc), MasterProgress::busy);
  EXPECT_TRUE(master.awaiting_acknowledge());
  EXPECT_EQ(plc.controlword & (cw::new_set_point | cw::relative), cw::new_set_point | cw::relative);
  EXPECT_EQ(plc.target_position_nm, 90'000'000);
}

TEST(Cia402Master, AMoveWithItsProfileWritesTheProfileObjects) {
  PlcObjects plc;
  MasterSetPoint move;
  move.target_position_nm = 5;
  move.with_profile = true;
  move.profile_velocity_um_s = 100'000;
  move.profile_acceleration_um_s2 = 2'000'000;
  move.profile_deceleration_um_s2 = 3'000'000;
  Cia402Master master;
  EXPECT_EQ(master.move(fw::unit::state_bits(DriveState::operation_enabled), move, plc),
            MasterProgress::busy);
  EXPECT_EQ(plc.profile_velocity_um_s, 100'000u);
  EXPECT_EQ(plc.profile_acceleration_um_s2, 2'000'000u);
  EXPECT_EQ(plc.profile_deceleration_um_s2, 3'000'000u);
  // Without it, the unit keeps the profile it holds.
  PlcObjects kept;
  kept.profile_velocity_um_s = 7;
  Cia402Master other;
  move.with_profile = false;
  other.move(fw::unit::state_bits(DriveState::operation_enabled), move, kept);
  EXPECT_EQ(kept.profile_velocity_um_s, 7u);
  // And no move outside Operation enabled.
  Cia402Master idle;
  PlcObjects off;
  EXPECT_EQ(idle.move(fw::unit::state_bits(DriveState::switched_on), move, off),
            MasterProgress::refused);
  EXPECT_EQ(off.controlword, 0);
}

TEST(Cia402Master, ResetsAFaultOnTheRisingEdgeOfBit7) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  // Bit 7 left high before the fault: the master takes it low first, or no edge comes.
  PlcObjects high = b.unit.plc();
  high.controlword = cmd::enable_operation | cw::fault_reset;
  b.unit.set_plc(high);
  b.tick();
  b.axis.illegal_transitions = 1;
  b.run_ms(10);
  ASSERT_EQ(state_of(b), DriveState::fault);  // bit 7 still high: no edge, no reset
  Cia402Master master;
  std::vector<std::uint16_t> controlwords;
  const auto progress = run(
      b, [&](std::uint16_t s, PlcObjects& p) { return master.fault_reset(s, p); }, &controlwords);
  EXPECT_EQ(progress, MasterProgress::done);
  EXPECT_EQ(state_of(b), DriveState::switch_on_disabled);
  const std::vector<std::uint16_t> expected{cmd::disable_voltage, cw::fault_reset,
                                            cmd::disable_voltage};
  EXPECT_EQ(controlwords, expected);
  EXPECT_TRUE(enable(b));
}

TEST(Cia402Master, KeepsResettingWhileTheCauseIsPresentAndCancelDropsBit7) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  b.axis.illegal_transitions = 1;
  b.run_ms(10);
  Cia402Master master;
  int glitches = 1;
  const auto progress = run(
      b,
      [&](std::uint16_t s, PlcObjects& p) {
        b.axis.illegal_transitions = ++glitches;  // the encoder keeps glitching
        return master.fault_reset(s, p);
      },
      nullptr, 20);
  EXPECT_EQ(progress, MasterProgress::busy);
  EXPECT_EQ(state_of(b), DriveState::fault);
  PlcObjects plc = b.unit.plc();
  ASSERT_NE(plc.controlword & cw::fault_reset, 0);
  master.cancel(plc);
  EXPECT_EQ(plc.controlword & cw::fault_reset, 0);
}

TEST(Cia402Master, QuickStopsHaltsAndDisables) {
  UnitBench<> b;
  ASSERT_TRUE(enable(b));
  PlcObjects plc = b.unit.plc();
  Cia402Master::halt(true, plc);
  EXPECT_EQ(plc.controlword, cmd::enable_operation | cw::halt);
  Cia402Master::halt(false, plc);
  EXPECT_EQ(plc.controlword, cmd::enable_operation);

  Cia402Master master;
  EXPECT_EQ(run(b, [&](std::uint16_t s, PlcObjects& p) { return master.quick_stop(s, p); }),
            MasterProgress::done);
  EXPECT_TRUE(state_of(b) == DriveState::quick_stop_active ||
              state_of(b) == DriveState::switch_on_disabled);
  EXPECT_EQ(b.unit.plc().controlword, cmd::quick_stop);
  ASSERT_TRUE(b.run_until(
      [&] {
        return state_of(b) == DriveState::switch_on_disabled ||
               state_of(b) == DriveState::quick_stop_active;
      },
      1000));
  EXPECT_EQ(run(b, [&](std::uint16_t s, PlcObjects& p) { return master.enable(s, p); }),
            MasterProgress::done);
  EXPECT_EQ(run(b, [&](std::uint16_t s, PlcObjects& p) { return master.disable(s, p); }),
            MasterProgress::done);
  EXPECT_EQ(state_of(b), DriveState::ready_to_switch_on);
}

}  // namespace
}  // namespace servopneu::test
