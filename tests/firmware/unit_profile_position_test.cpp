// The set-point handshake (bits 4/12), absolute and relative targets, the clamp (bit 11)
// and single-set-point buffering of Profile Position mode.
#include "firmware/unit/plc/profile_position.hpp"

#include <gtest/gtest.h>

namespace {

using namespace servopneu::fw::unit;

constexpr std::uint16_t kEnable = 0x0F;
constexpr std::uint16_t kNew = cw::new_set_point;
constexpr std::uint16_t kImmediate = cw::change_set_immediately;
constexpr std::uint16_t kRelative = cw::relative;
constexpr PositionLimits kLimits{5'000'000, 195'000'000};

MoveRequest target(std::int32_t nm) {
  MoveRequest r;
  r.target_nm = nm;
  return r;
}

TEST(ProfilePosition, HandshakeLatchesOnRisingEdgeOnly) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  EXPECT_FALSE(pp.step(kEnable, target(150'000'000), kLimits, true));
  EXPECT_FALSE(pp.acknowledged());
  EXPECT_TRUE(pp.step(kEnable | kNew, target(150'000'000), kLimits, true));
  EXPECT_TRUE(pp.acknowledged());
  EXPECT_EQ(pp.active().target_nm, 150'000'000);
  // Bit 4 held: no second latch even if the target register changes.
  EXPECT_FALSE(pp.step(kEnable | kNew, target(60'000'000), kLimits, false));
  EXPECT_EQ(pp.active().target_nm, 150'000'000);
  EXPECT_TRUE(pp.acknowledged());
  EXPECT_FALSE(pp.step(kEnable, target(60'000'000), kLimits, false));
  EXPECT_FALSE(pp.acknowledged());  // bit 4 cleared -> bit 12 cleared
}

TEST(ProfilePosition, RelativeMovesAddToThePrecedingTargetExactly) {
  ProfilePosition pp;
  pp.hold(100'000'123);
  pp.step(kEnable | kNew | kRelative, target(1'000'001), kLimits, true);
  EXPECT_EQ(pp.active().target_nm, 101'000'124);
  pp.step(kEnable, target(0), kLimits, true);
  pp.step(kEnable | kNew | kRelative, target(-2'000'000), kLimits, true);
  EXPECT_EQ(pp.active().target_nm, 99'000'124);
}

TEST(ProfilePosition, RelativeSetPointDuringAMoveAddsToTheActiveTarget) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  pp.step(kEnable | kNew, target(150'000'000), kLimits, true);
  pp.step(kEnable, target(0), kLimits, false);
  // Buffered (bit 5 clear) while moving: relative to the target the move is heading for,
  // not to where the demand is now.
  EXPECT_FALSE(pp.step(kEnable | kNew | kRelative, target(10'000'000), kLimits, false));
  ASSERT_TRUE(pp.has_buffered());
  pp.step(kEnable, target(0), kLimits, false);
  EXPECT_TRUE(pp.step(kEnable, target(0), kLimits, true));
  EXPECT_EQ(pp.active().target_nm, 160'000'000);
}

TEST(ProfilePosition, RelativeSetPointIsRelativeToTheBufferedOne) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  pp.step(kEnable | kNew, target(150'000'000), kLimits, true);
  pp.step(kEnable, target(0), kLimits, false);
  pp.step(kEnable | kNew, target(60'000'000), kLimits, false);  // buffered
  ASSERT_TRUE(pp.has_buffered());
  pp.step(kEnable, target(0), kLimits, false);
  // Change immediately, relative: the preceding target is the buffered 60 mm, not the
  // active 150 mm (positioning option 0x60F2 bits 0-1 = 00).
  EXPECT_TRUE(pp.step(kEnable | kNew | kImmediate | kRelative, target(5'000'001), kLimits, false));
  EXPECT_EQ(pp.active().target_nm, 65'000'001);
  EXPECT_FALSE(pp.has_buffered());
}

TEST(ProfilePosition, ClampsToSoftwareLimitsAndFlagsIt) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  pp.step(kEnable | kNew, target(250'000'000), kLimits, true);
  EXPECT_EQ(pp.active().target_nm, 195'000'000);
  EXPECT_TRUE(pp.limit_active());
  pp.step(kEnable, target(0), kLimits, true);
  pp.step(kEnable | kNew, target(-7), kLimits, true);
  EXPECT_EQ(pp.active().target_nm, 5'000'000);
  EXPECT_TRUE(pp.limit_active());
  pp.step(kEnable, target(0), kLimits, true);
  pp.step(kEnable | kNew, target(120'000'000), kLimits, true);
  EXPECT_FALSE(pp.limit_active());
  // A relative move near int32 overflow clamps instead of wrapping.
  pp.step(kEnable, target(0), kLimits, true);
  pp.step(kEnable | kNew | kRelative, target(2'147'483'647), kLimits, true);
  EXPECT_EQ(pp.active().target_nm, 195'000'000);
}

TEST(ProfilePosition, SingleSetPointIsBufferedUntilTheMoveIsDone) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  pp.step(kEnable | kNew, target(150'000'000), kLimits, true);
  pp.step(kEnable, target(0), kLimits, false);
  // New set-point during the move, bit 5 clear: buffered, acknowledged, not active yet.
  EXPECT_FALSE(pp.step(kEnable | kNew, target(60'000'000), kLimits, false));
  EXPECT_TRUE(pp.acknowledged());
  EXPECT_TRUE(pp.has_buffered());
  EXPECT_EQ(pp.active().target_nm, 150'000'000);
  pp.step(kEnable, target(0), kLimits, false);
  // A third one while the buffer is full is not acknowledged.
  pp.step(kEnable | kNew, target(70'000'000), kLimits, false);
  EXPECT_FALSE(pp.acknowledged());
  // The move finishes: the buffered one becomes active, then the waiting one is accepted.
  EXPECT_TRUE(pp.step(kEnable | kNew, target(70'000'000), kLimits, true));
  EXPECT_EQ(pp.active().target_nm, 60'000'000);
  EXPECT_TRUE(pp.acknowledged());
  EXPECT_TRUE(pp.has_buffered());
}

TEST(ProfilePosition, BitFourAlreadySetWhenEnabledIsNoEdge) {
  ProfilePosition pp;
  pp.hold(100'000'000, kEnable | kNew);
  EXPECT_FALSE(pp.step(kEnable | kNew, target(150'000'000), kLimits, true));
  EXPECT_EQ(pp.active().target_nm, 100'000'000);
  pp.step(kEnable, target(150'000'000), kLimits, true);
  EXPECT_TRUE(pp.step(kEnable | kNew, target(150'000'000), kLimits, true));
}

TEST(ProfilePosition, ChangeSetImmediatelyReplacesTheMove) {
  ProfilePosition pp;
  pp.hold(100'000'000);
  pp.step(kEnable | kNew, target(150'000'000), kLimits, true);
  pp.step(kEnable, target(0), kLimits, false);
  EXPECT_TRUE(pp.step(kEnable | kNew | kImmediate, target(60'000'000), kLimits, false));
  EXPECT_EQ(pp.active().target_nm, 60'000'000);
  EXPECT_FALSE(pp.has_buffered());
}

}  // namespace
