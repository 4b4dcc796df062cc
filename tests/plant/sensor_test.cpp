// Sensor formats as the firmware drivers read them: encoder counts and A/B line states, fine
// interpolator counts, SSI Gray frames with latency and faults, 12-bit pressure codes.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "plant/position_sensor.hpp"
#include "plant/pressure_sensor.hpp"
#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

std::vector<PositionSample> ramp(double t0, double x0, double x1, int n, double dt = 1e-4) {
  std::vector<PositionSample> s;
  for (int i = 0; i <= n; ++i) s.push_back({t0 + i * dt, x0 + (x1 - x0) * i / n});
  return s;
}

TEST(Quadrature, StatesOfTheCountModFour) {
  EXPECT_EQ(quadrature_state(0), 0b00);
  EXPECT_EQ(quadrature_state(1), 0b10);
  EXPECT_EQ(quadrature_state(2), 0b11);
  EXPECT_EQ(quadrature_state(3), 0b01);
  EXPECT_EQ(quadrature_state(4), 0b00);
  EXPECT_EQ(quadrature_state(-1), 0b01);  // negative counts wrap the same way
  EXPECT_EQ(quadrature_state(-2), 0b11);
}

TEST(IncrementalEncoder, CountIsFloorOfPositionOverResolution) {
  IncrementalEncoder enc(10e-6, 0.0, 1);
  enc.reset(0.1);
  EXPECT_EQ(enc.count(), 10000);
  enc.reset(25.5e-6);
  EXPECT_EQ(enc.count(), 2);
  enc.reset(-0.5e-6);  // on the cap-end stop, compressed a little
  EXPECT_EQ(enc.count(), -1);
  EXPECT_EQ(enc.line_state(), 0b01);
  EXPECT_TRUE(enc.transitions().empty());
}

TEST(IncrementalEncoder, ForwardAndBackwardTransitionsInOrder) {
  IncrementalEncoder enc(10e-6, 0.0, 1);
  enc.reset(0.5e-6);                          // count 0
  enc.update(ramp(0.0, 0.5e-6, 45.5e-6, 9));  // to count 4
  const std::vector<std::uint8_t> forward(enc.transitions().begin(), enc.transitions().end());
  EXPECT_EQ(forward, (std::vector<std::uint8_t>{0b10, 0b11, 0b01, 0b00}));
  EXPECT_EQ(enc.count(), 4);
  enc.update(ramp(0.001, 45.5e-6, 15.5e-6, 3));  // back to count 1
  const std::vector<std::uint8_t> backward(enc.transitions().begin(), enc.transitions().end());
  EXPECT_EQ(backward, (std::vector<std::uint8_t>{0b01, 0b11, 0b10}));
  EXPECT_EQ(enc.count(), 1);
  // Each transition changes exactly one line (Gray sequence): what a 4x decoder requires.
  std::uint8_t previous = quadrature_state(4);
  for (const std::uint8_t s : backward) {
    const int changed = __builtin_popcount(static_cast<unsigned>(s ^ previous));
    EXPECT_EQ(changed, 1);
    previous = s;
  }
}

TEST(IncrementalEncoder, AJumpOfSeveralCountsEmitsEveryIntermediateState) {
  IncrementalEncoder enc(10e-6, 0.0, 1);
  enc.reset(0.0);
  const std::vector<PositionSample> jump{{0.0, 0.0}, {1e-4, 75e-6}};
  enc.update(jump);
  EXPECT_EQ(enc.transitions().size(), 7U);
  EXPECT_EQ(enc.transitions().back(), quadrature_state(7));
}

TEST(IncrementalEncoder, FollowsTheModelTrajectoryInsideOnePeriod) {
  AxisModel model(test::preset("dsnu25"));
  model.reset_at_rest(0.1);
  IncrementalEncoder enc(model.params().sensor);
  enc.reset(model.state().x_m);
  const std::int64_t start = enc.count();
  std::size_t total = 0;
  for (int k = 0; k < 50; ++k) {
    model.advance(0.002, ActuatorCommand{8.0, 0});
    ASSERT_GT(model.substep_positions().size(), 2U);  // several samples per period
    enc.update(model.substep_positions());
    total += enc.transitions().size();
  }
  EXPECT_EQ(enc.count(), static_cast<std::int64_t>(std::floor(model.state().x_m / 10e-6)));
  EXPECT_GE(static_cast<std::int64_t>(total), enc.count() - start);  // >= net counts
  EXPECT_GT(enc.count() - start, 1000);
}

TEST(IncrementalEncoder, NoiseIsSeededAndReproducible) {
  const auto counts = [](unsigned seed) {
    IncrementalEncoder enc(10e-6, 5e-6, seed);
    enc.reset(0.1);
    std::vector<std::int64_t> c;
    for (int i = 0; i < 50; ++i) {
      const std::vector<PositionSample> s{{i * 1e-3, 0.1 + 5e-6}};
      enc.update(s);
      c.push_back(enc.count());
    }
    return c;
  };
  EXPECT_EQ(counts(3), counts(3));
  EXPECT_NE(counts(3), counts(4));
}

TEST(FineIncrementalEncoder, InterpolatorCount) {
  SensorParams p;
  FineIncrementalEncoder enc(p);
  EXPECT_DOUBLE_EQ(enc.resolution_m(), 4e-6 / 1024);
  enc.reset(0.0);
  EXPECT_EQ(enc.count(), 0);
  const std::vector<PositionSample> s{{0.0, 0.0}, {1e-3, 1e-3}};
  enc.update(s);
  EXPECT_EQ(enc.count(), 256000);  // 1 mm / (4 um / 1024)
}

TEST(Gray, EncodeDecodeRoundTrip) {
  EXPECT_EQ(gray_encode(0), 0U);
  EXPECT_EQ(gray_encode(1), 1U);
  EXPECT_EQ(gray_encode(2), 3U);
  EXPECT_EQ(gray_encode(3), 2U);
  EXPECT_EQ(gray_encode(4), 6U);
  for (std::uint32_t v : {0U, 1U, 123456U, (1U << 24) - 1U})
    EXPECT_EQ(gray_decode(gray_encode(v)), v);
}

TEST(SsiTransducer, FrameLayout) {
  SensorParams p;
  SsiTransducer ssi(p);
  ssi.reset(0.0, 0.123456);
  const auto frame = ssi.read_frame(1.0);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(*frame & 1U, 0U);                                 // no alarm
  EXPECT_EQ(*frame >> 25, 0U);                                // 25 bits only
  EXPECT_EQ(gray_decode((*frame >> 1) & 0xFFFFFF), 123456U);  // bits 24..1: Gray of x/1um
  EXPECT_EQ(ssi.make_frame(5, true), (gray_encode(5) << 1) | 1U);
  EXPECT_EQ(ssi.position_count(-1e-4), 0U);        // unsigned: clamped at zero
  EXPECT_EQ(ssi.position_count(0.0004996), 500U);  // rounded
}

TEST(SsiTransducer, ReportsThePositionOfTheLatencyEarlier) {
  SensorParams p;  // 0.5 ms latency
  SsiTransducer ssi(p);
  ssi.reset(0.0, 0.1);
  // Moving at 1 m/s: 1 um every microsecond.
  std::vector<PositionSample> s;
  for (int i = 1; i <= 40; ++i) s.push_back({i * 50e-6, 0.1 + i * 50e-6});
  ssi.update(s);
  const double t_read = 2e-3;
  const auto frame = ssi.read_frame(t_read);
  ASSERT_TRUE(frame.has_value());
  const double expected_m = 0.1 + (t_read - 0.5e-3);
  EXPECT_EQ(gray_decode((*frame >> 1) & 0xFFFFFF),
            static_cast<std::uint32_t>(std::lround(expected_m / 1e-6)));
}

TEST(SsiTransducer, FaultInjection) {
  SsiTransducer ssi(SensorParams{});
  ssi.reset(0.0, 0.05);
  ssi.set_fault(SsiFault::stuck_line);
  EXPECT_EQ(ssi.read_frame(0.01), std::optional<std::uint32_t>(0x1FFFFFFU));
  ssi.set_fault(SsiFault::dead_line);
  EXPECT_FALSE(ssi.read_frame(0.01).has_value());
  ssi.set_fault(SsiFault::alarm);
  const auto frame = ssi.read_frame(0.01);
  ASSERT_TRUE(frame.has_value());
  EXPECT_EQ(*frame & 1U, 1U);
  EXPECT_EQ(gray_decode((*frame >> 1) & 0xFFFFFF), 50000U);  // the position is still there
  ssi.set_fault(SsiFault::none);
  EXPECT_EQ(*ssi.read_frame(0.01) & 1U, 0U);
}

TEST(PressureSensor, TwelveBitCodes) {
  EXPECT_EQ(PressureSensor::code_without_noise(0.0), 0);
  EXPECT_EQ(PressureSensor::code_without_noise(10e5), 4095);
  EXPECT_EQ(PressureSensor::code_without_noise(12e5), 4095);  // clamped
  EXPECT_EQ(PressureSensor::code_without_noise(-1.0), 0);
  EXPECT_EQ(PressureSensor::code_without_noise(kAtmosphericPressurePa), 415);  // 414.8
  EXPECT_EQ(PressureSensor::code_without_noise(7.013e5), 2872);                // 2871.8
  EXPECT_NEAR(PressureSensor::pressure_pa(2872), 7.013e5, 10e5 / 4095);
  PressureSensor a(2000.0, 9), b(2000.0, 9), c(2000.0, 10);
  int differ = 0;
  for (int i = 0; i < 20; ++i) {
    const auto ca = a.code(4e5);
    EXPECT_EQ(ca, b.code(4e5));
    differ += ca != c.code(4e5);
    EXPECT_NEAR(ca, 1638, 20);
  }
  EXPECT_GT(differ, 0);
}

}  // namespace
}  // namespace servopneu::plant
