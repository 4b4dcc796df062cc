// Every transition of the CiA 402 power state machine and the statusword decoding of
// docs/plc.md (IEC 61800-7-201).
#include "firmware/unit/plc/cia402.hpp"

#include <gtest/gtest.h>

namespace {

using servopneu::fw::unit::Cia402StateMachine;
using servopneu::fw::unit::Command;
using servopneu::fw::unit::decode_command;
using servopneu::fw::unit::DriveState;
using servopneu::fw::unit::state_bits;

constexpr std::uint16_t kShutdown = 0x06;
constexpr std::uint16_t kSwitchOn = 0x07;
constexpr std::uint16_t kEnable = 0x0F;
constexpr std::uint16_t kDisableVoltage = 0x00;
constexpr std::uint16_t kQuickStop = 0x02;
constexpr std::uint16_t kFaultReset = 0x80;

// The CiA 402 decoding rules (docs/plc.md), applied to a statusword.
DriveState decode_state(std::uint16_t sw) {
  if ((sw & 0x4F) == 0x00) return DriveState::not_ready_to_switch_on;
  if ((sw & 0x4F) == 0x40) return DriveState::switch_on_disabled;
  if ((sw & 0x6F) == 0x21) return DriveState::ready_to_switch_on;
  if ((sw & 0x6F) == 0x23) return DriveState::switched_on;
  if ((sw & 0x6F) == 0x27) return DriveState::operation_enabled;
  if ((sw & 0x6F) == 0x07) return DriveState::quick_stop_active;
  if ((sw & 0x4F) == 0x0F) return DriveState::fault_reaction_active;
  if ((sw & 0x4F) == 0x08) return DriveState::fault;
  ADD_FAILURE() << "statusword 0x" << std::hex << sw << " decodes to no state";
  return DriveState::not_ready_to_switch_on;
}

class Cia402Test : public ::testing::Test {
 protected:
  DriveState step(std::uint16_t cw) {
    in.controlword = cw;
    return sm.step(in);
  }
  // Drives to `target` along the standard's path from power-up.
  void drive_to(DriveState target) {
    in.initialised = true;
    step(0);
    if (target == DriveState::switch_on_disabled) return;
    step(kShutdown);
    if (target == DriveState::ready_to_switch_on) return;
    step(kSwitchOn);
    if (target == DriveState::switched_on) return;
    step(kEnable);
  }
  Cia402StateMachine sm;
  Cia402StateMachine::Inputs in;
};

TEST(Cia402Decode, StateBitsDecodeAsThePlcInterfaceSays) {
  for (auto s :
       {DriveState::not_ready_to_switch_on, DriveState::switch_on_disabled,
        DriveState::ready_to_switch_on, DriveState::switched_on, DriveState::operation_enabled,
        DriveState::quick_stop_active, DriveState::fault_reaction_active, DriveState::fault}) {
    EXPECT_EQ(decode_state(state_bits(s)), s);
  }
}

TEST(Cia402Decode, Commands) {
  EXPECT_EQ(decode_command(kShutdown), Command::shutdown);
  EXPECT_EQ(decode_command(kSwitchOn), Command::switch_on);
  EXPECT_EQ(decode_command(kEnable), Command::enable_operation);
  EXPECT_EQ(decode_command(kDisableVoltage), Command::disable_voltage);
  EXPECT_EQ(decode_command(kQuickStop), Command::quick_stop);
  EXPECT_EQ(decode_command(kEnable | 0x10 | 0x40), Command::enable_operation);  // bits 4-6 free
  EXPECT_EQ(decode_command(0x0B), Command::quick_stop);                         // bit 2 low
  EXPECT_EQ(decode_command(0x8F), Command::none);                               // fault reset
}

TEST_F(Cia402Test, PowerUpWaitsForInitialisation) {  // transition 1
  EXPECT_EQ(step(kShutdown), DriveState::not_ready_to_switch_on);
  in.initialised = true;
  EXPECT_EQ(step(kShutdown), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, EnableSequence) {  // 2, 3, 4
  in.initialised = true;
  step(0);
  EXPECT_EQ(step(kShutdown), DriveState::ready_to_switch_on);
  EXPECT_EQ(step(kSwitchOn), DriveState::switched_on);
  EXPECT_EQ(step(kEnable), DriveState::operation_enabled);
}

TEST_F(Cia402Test, EnableFromSwitchOnDisabledNeedsShutdownFirst) {
  drive_to(DriveState::switch_on_disabled);
  EXPECT_EQ(step(kSwitchOn), DriveState::switch_on_disabled);
  EXPECT_EQ(step(kEnable), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, EnableOperationHeldPassesThroughSwitchedOn) {  // 3 then 4
  drive_to(DriveState::ready_to_switch_on);
  EXPECT_EQ(step(kEnable), DriveState::switched_on);
  EXPECT_EQ(step(kEnable), DriveState::operation_enabled);
}

TEST_F(Cia402Test, DisableOperation) {  // 5
  drive_to(DriveState::operation_enabled);
  EXPECT_EQ(step(kSwitchOn), DriveState::switched_on);
}

TEST_F(Cia402Test, SwitchedOnShutdown) {  // 6
  drive_to(DriveState::switched_on);
  EXPECT_EQ(step(kShutdown), DriveState::ready_to_switch_on);
}

TEST_F(Cia402Test, ReadyDisableVoltageAndQuickStop) {  // 7
  drive_to(DriveState::ready_to_switch_on);
  EXPECT_EQ(step(kDisableVoltage), DriveState::switch_on_disabled);
  step(kShutdown);
  EXPECT_EQ(step(kQuickStop), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, EnabledShutdown) {  // 8
  drive_to(DriveState::operation_enabled);
  EXPECT_EQ(step(kShutdown), DriveState::ready_to_switch_on);
}

TEST_F(Cia402Test, EnabledDisableVoltage) {  // 9
  drive_to(DriveState::operation_enabled);
  EXPECT_EQ(step(kDisableVoltage), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, SwitchedOnDisableVoltageAndQuickStop) {  // 10
  drive_to(DriveState::switched_on);
  EXPECT_EQ(step(kDisableVoltage), DriveState::switch_on_disabled);
  drive_to(DriveState::switched_on);
  EXPECT_EQ(step(kQuickStop), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, QuickStopRampsThenSwitchOnDisabled) {  // 11, 12
  drive_to(DriveState::operation_enabled);
  EXPECT_EQ(step(kQuickStop), DriveState::quick_stop_active);
  EXPECT_EQ(step(kQuickStop), DriveState::quick_stop_active);  // still braking
  in.quick_stop_done = true;
  EXPECT_EQ(step(kQuickStop), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, QuickStopDisableVoltageEndsIt) {  // 12 by command
  drive_to(DriveState::operation_enabled);
  step(kQuickStop);
  EXPECT_EQ(step(kDisableVoltage), DriveState::switch_on_disabled);
}

TEST_F(Cia402Test, QuickStopOptionStayReturnsToEnabled) {  // 16
  in.quick_stop_stays = true;
  drive_to(DriveState::operation_enabled);
  step(kQuickStop);
  EXPECT_EQ(step(kEnable), DriveState::quick_stop_active);  // not before the axis stopped
  in.quick_stop_done = true;
  EXPECT_EQ(step(kQuickStop), DriveState::quick_stop_active);
  EXPECT_EQ(step(kEnable), DriveState::operation_enabled);
}

TEST_F(Cia402Test, FaultFromEveryStateAndReset) {  // 13, 14, 15
  for (auto target : {DriveState::switch_on_disabled, DriveState::ready_to_switch_on,
                      DriveState::switched_on, DriveState::operation_enabled}) {
    sm = Cia402StateMachine{};
    in = {};
    drive_to(target);
    ASSERT_EQ(sm.state(), target);
    in.fault_detected = true;
    EXPECT_EQ(step(kEnable), DriveState::fault_reaction_active);
    in.fault_detected = false;
    EXPECT_EQ(step(kEnable), DriveState::fault_reaction_active);  // reaction not done
    in.fault_reaction_done = true;
    EXPECT_EQ(step(kEnable), DriveState::fault);
    EXPECT_EQ(step(kEnable | kFaultReset), DriveState::switch_on_disabled);
  }
}

TEST_F(Cia402Test, FaultInNotReadyToSwitchOn) {
  in.fault_detected = true;
  EXPECT_EQ(step(0), DriveState::fault_reaction_active);
}

TEST_F(Cia402Test, FaultResetNeedsARisingEdgeAndNoCause) {
  drive_to(DriveState::operation_enabled);
  in.fault_detected = true;
  in.fault_reaction_done = true;
  step(kFaultReset);  // bit 7 already high when the fault comes
  in.fault_detected = false;
  EXPECT_EQ(step(kFaultReset), DriveState::fault);  // level, not edge: stays
  in.fault_cause_present = true;
  step(0);
  EXPECT_EQ(step(kFaultReset), DriveState::fault);  // edge, but the cause persists
  in.fault_cause_present = false;
  EXPECT_EQ(step(kFaultReset), DriveState::fault);  // no new edge
  step(0);
  EXPECT_EQ(step(kFaultReset), DriveState::switch_on_disabled);
}

}  // namespace
