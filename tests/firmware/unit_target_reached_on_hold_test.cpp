// Target reached (bit 10) waits for the position law's hold (UnitConfig::
// target_reached_on_hold, holding 1036; positioning_unit.hpp, law_holds_target()): the one-
// count window alone rose on a reading one count above the target that the product law was
// still working on, and fell with the lurch that followed. Once up, bit 10 stays while the
// reading is in the window, whether the law holds or not.
#include <gtest/gtest.h>

#include <cstdint>

#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace fw = servopneu::fw;
using servopneu::test::UnitBench;
using namespace servopneu::fw::unit;

// A PID that reports itself as the product law with an end-game hold the test sets, as the
// unit asks the law bank (selected(), product_smc().signals().holding).
struct HoldReportingLaw {
  struct Signals {
    bool holding = false;
  };
  struct Product {
    Signals sig{};
    const Signals& signals() const { return sig; }
  };
  fw::control::Pid<float> pid{};
  Product product{};
  void reset() { pid.reset(); }
  float update(const fw::ControlInput<float>& in) { return pid.update(in); }
  fw::control::LawKind selected() const { return fw::control::LawKind::product_smc; }
  const Product& product_smc() const { return product; }
};

// The bench's gains (found through the argument's namespace by UnitBench's constructor).
void tune_for_bench(HoldReportingLaw& law) {
  servopneu::test::tune_for_bench(law.pid);
}

constexpr std::int32_t kCountNm = 10'000;
constexpr std::int32_t kTargetNm = 100'000'000;

struct Bench : UnitBench<HoldReportingLaw> {
  void holding(bool h) { unit.law().product.sig.holding = h; }
  // The piston blocked half a count above the target (the reading one count above it,
  // inside the one-count window), the move there done.
  bool start(bool on_hold, float law_count_m = 10e-6f) {
    auto p = unit.parameters();
    p.unit.target_reached_on_hold = on_hold;
    p.law.product_smc.endgame.count_m = law_count_m;
    if (!unit.set_parameters(p)) return false;
    axis.x_m = (kTargetNm + 3 * kCountNm / 2) * 1e-9;
    axis.stuck = true;
    write32(10, kCountNm);  // position window: one count
    write(12, {10});        // for 10 ms
    if (!enable()) return false;
    move(kTargetNm);
    return true;
  }
};

TEST(TargetReachedOnHold, BitTenWaitsForTheLawsHold) {
  Bench b;
  ASSERT_TRUE(b.start(true));
  b.run_ms(200);
  EXPECT_FALSE(b.status(sw::target_reached)) << "in the window, but the law still works on it";
  b.holding(true);
  b.run_ms(20);  // the window time (10 ms) from the hold on
  EXPECT_TRUE(b.status(sw::target_reached));
}

TEST(TargetReachedOnHold, OnceUpItStaysWhileInTheWindowWhenTheLawLeavesTheHold) {
  Bench b;
  ASSERT_TRUE(b.start(true));
  b.holding(true);
  b.run_ms(100);
  ASSERT_TRUE(b.status(sw::target_reached));
  b.holding(false);
  b.run_ms(100);
  EXPECT_TRUE(b.status(sw::target_reached)) << "the reading never left the window";
  // Out of the window it falls, as without the option.
  b.axis.x_m = (kTargetNm + 5 * kCountNm / 2) * 1e-9;
  b.run_ms(10);
  EXPECT_FALSE(b.status(sw::target_reached));
}

TEST(TargetReachedOnHold, OffTheWindowAloneAsBefore) {
  Bench b;
  ASSERT_TRUE(b.start(false));
  b.run_ms(100);
  EXPECT_TRUE(b.status(sw::target_reached));
}

TEST(TargetReachedOnHold, AWindowOfManyOfTheLawsCountsHasTheWindowAlone) {
  // A 1 um sensor under the one-count (10 um) window of the 0.01 mm encoder: the law's hold
  // on one of the ten counts would be far stricter than the window.
  Bench b;
  ASSERT_TRUE(b.start(true, 1e-6f));
  b.run_ms(100);
  EXPECT_TRUE(b.status(sw::target_reached));
}

TEST(TargetReachedOnHold, ALawWithoutAHoldHasTheWindowAlone) {
  // The bench's plain PID: no hold to wait for, the option on (the default).
  UnitBench<> b;
  ASSERT_TRUE(b.unit.parameters().unit.target_reached_on_hold);
  b.axis.x_m = (kTargetNm + 3 * kCountNm / 2) * 1e-9;
  b.axis.stuck = true;
  b.write32(10, kCountNm);
  b.write(12, {10});
  ASSERT_TRUE(b.enable());
  b.move(kTargetNm);
  b.run_ms(100);
  EXPECT_TRUE(b.status(sw::target_reached));
}

}  // namespace
