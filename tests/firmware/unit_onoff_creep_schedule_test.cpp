// The unit leaves the product law's creep schedule off on the on/off valves
// (firmware/control/smc_creep_schedule.hpp, pulsed_actuator; positioning_unit.hpp).
#include <gtest/gtest.h>

#include "firmware/unit/positioning_unit.hpp"

namespace {

namespace fw = servopneu::fw;

TEST(UnitOnOffActuator, TheCreepScheduleFollowsTheActuatorKind) {
  fw::unit::PositioningUnit<float> unit;
  EXPECT_FALSE(unit.law().params().product_smc.creep_schedule.pulsed_actuator);
  auto p = unit.parameters();
  p.actuator.kind = fw::drivers::ActuatorKind::onoff;
  ASSERT_TRUE(unit.set_parameters(p));
  EXPECT_TRUE(unit.law().params().product_smc.creep_schedule.pulsed_actuator);
  // The parameter itself stays as set: the flag is the actuator's, not the user's switch.
  EXPECT_TRUE(unit.parameters().law.product_smc.creep_schedule.enabled);
  p.actuator.kind = fw::drivers::ActuatorKind::proportional;
  ASSERT_TRUE(unit.set_parameters(p));
  EXPECT_FALSE(unit.law().params().product_smc.creep_schedule.pulsed_actuator);
}

}  // namespace
