// Valve DAC scaling, pressure ADC conversion and the on/off valve modulator.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/drivers/onoff_valves.hpp"
#include "firmware/drivers/pressure_adc.hpp"
#include "firmware/drivers/valve_dac.hpp"

namespace dr = servopneu::fw::drivers;

TEST(ValveDac, NominalScale) {
  dr::ValveDac<float> dac;
  EXPECT_EQ(dac.to_code(0.f), 32768);  // 32767.5 rounds up: 5.00008 V
  EXPECT_EQ(dac.to_code(1.f), 65535);
  EXPECT_EQ(dac.to_code(-1.f), 0);
  EXPECT_EQ(dac.to_code(0.5f), 49151);  // 7.5 V
  EXPECT_NEAR(dr::ValveDac<float>::code_to_volts(65535), 10.0, 1e-6);
  EXPECT_NEAR(dr::ValveDac<float>::code_to_volts(32768), 5.0 + 10.0 / 65535 / 2, 1e-6);
  EXPECT_FALSE(dac.clamped());
}

TEST(ValveDac, ClampsAndSurvivesNaN) {
  dr::ValveDac<float> dac;
  EXPECT_EQ(dac.to_code(2.f), 65535);
  EXPECT_TRUE(dac.clamped());
  EXPECT_EQ(dac.to_code(-7.f), 0);
  EXPECT_TRUE(dac.clamped());
  EXPECT_EQ(dac.to_code(std::numeric_limits<float>::quiet_NaN()), 32768);
  EXPECT_TRUE(dac.clamped());
  EXPECT_EQ(dac.to_code(std::numeric_limits<float>::infinity()), 32768);
}

TEST(ValveDac, OffsetAndGainCalibration) {
  // A valve that closes at 5.1 V and whose span is trimmed to 90 %.
  dr::ValveDac<float> dac({5.1f, 0.9f, 1.f});
  EXPECT_EQ(dac.to_code(0.f), 33423);  // round(5.1 / 10 * 65535)
  EXPECT_EQ(dac.to_code(1.f), dr::ValveDac<float>::volts_to_code(5.1f + 4.5f));
  EXPECT_EQ(dac.to_code(-1.f), dr::ValveDac<float>::volts_to_code(0.6f));
  // Offset pushes the extreme beyond 10 V: clamped to the DAC.
  dr::ValveDac<float> high({5.5f, 1.f, 1.f});
  EXPECT_EQ(high.to_code(1.f), 65535);
  EXPECT_TRUE(high.clamped());
  EXPECT_EQ(high.to_code(0.9f), 65535);  // 10.0 V exactly
}

TEST(ValveDac, RoundTripWithinOneCode) {
  dr::ValveDac<float> dac({4.97f, 1.02f, 1.f});
  for (float u = -0.95f; u <= 0.95f; u += 0.0137f) {
    const float back = dac.to_u(dac.to_code(u));
    EXPECT_NEAR(back, u, 1.0 / (65535 * 0.5 * 1.02));
  }
}

TEST(PressureAdc, Scale) {
  using Adc = dr::PressureAdc<float>;
  EXPECT_EQ(Adc::to_pa(0), 0.f);
  EXPECT_FLOAT_EQ(Adc::to_pa(4095), 10e5f);
  EXPECT_NEAR(Adc::to_pa(2048), 2048.0 / 4095 * 10e5, 0.05);
  EXPECT_NEAR(Adc::to_pa(287), 0.70085e5, 10);  // ~ 0.7 bar abs
  EXPECT_TRUE(Adc::valid(4095));
  EXPECT_FALSE(Adc::valid(4096));
  EXPECT_FLOAT_EQ(Adc::to_pa(65535), 10e5f);
  for (std::uint16_t c = 0; c <= 4095; c += 13) EXPECT_EQ(Adc::to_code(Adc::to_pa(c)), c);
}

namespace {

// Mask sequence for a constant command over `ticks`.
std::uint32_t on_count(dr::OnOffValves<float>& v, float u, int ticks, std::uint8_t expect_dir) {
  std::uint32_t on = 0;
  for (int k = 0; k < ticks; ++k) {
    const std::uint8_t m = v.update(u);
    EXPECT_TRUE(m == 0 || m == expect_dir) << int(m);
    on += m != 0;
  }
  return on;
}

}  // namespace

TEST(OnOffValves, DirectionsAndFullCommand) {
  dr::OnOffValves<float> v;
  EXPECT_EQ(on_count(v, 1.f, 20, dr::onoff::extend), 20u);
  v.reset();
  EXPECT_EQ(on_count(v, -1.f, 20, dr::onoff::retract), 20u);
  v.reset();
  EXPECT_EQ(on_count(v, 0.f, 20, 0), 0u);
  EXPECT_EQ(dr::onoff::extend, 0b1001);
  EXPECT_EQ(dr::onoff::retract, 0b0110);
}

TEST(OnOffValves, PulseWidthAndMinimumOnTime) {
  dr::OnOffValves<float> v({5, 2, 0.02f});
  // -0.6 of 5 ticks: 3 on, 2 off, every period.
  const std::uint8_t want[] = {0b0110, 0b0110, 0b0110, 0, 0, 0b0110, 0b0110, 0b0110, 0, 0};
  for (std::uint8_t w : want) EXPECT_EQ(v.update(-0.6f), w);
  v.reset();
  // 0.25 of 5 = 1.25 ticks: shorter than min_on = 2 but at least half: stretched to 2.
  EXPECT_EQ(on_count(v, 0.25f, 50, dr::onoff::extend), 20u);
  v.reset();
  // 0.15 of 5 = 0.75 ticks: below half the minimum pulse, dropped.
  EXPECT_EQ(on_count(v, 0.15f, 50, dr::onoff::extend), 0u);
  v.reset();
  EXPECT_EQ(on_count(v, 0.01f, 50, dr::onoff::extend), 0u);  // dead band
}

TEST(OnOffValves, CommandIsLatchedPerPeriod) {
  dr::OnOffValves<float> v({4, 1, 0.02f});
  EXPECT_EQ(v.update(0.5f), dr::onoff::extend);  // period starts: 2 on-ticks
  EXPECT_EQ(v.update(-1.f), dr::onoff::extend);  // not cut short nor reversed
  EXPECT_EQ(v.update(-1.f), 0);
  EXPECT_EQ(v.update(-1.f), 0);
  EXPECT_EQ(v.update(-1.f), dr::onoff::retract);  // next period
}

TEST(OnOffValves, MeanDutyFollowsTheCommand) {
  dr::OnOffValves<float> v({10, 2, 0.02f});
  for (float u : {0.2f, 0.37f, 0.5f, 0.81f}) {
    v.reset();
    const double duty = on_count(v, u, 1000, dr::onoff::extend) / 1000.0;
    EXPECT_NEAR(duty, u, 0.05 + 1e-9) << u;  // one tick of rounding per period
  }
}

TEST(OnOffValves, NeverShortsAChamber) {
  dr::OnOffValves<float> v({3, 1, 0.0f});
  for (int k = 0; k < 300; ++k) {
    const float u = std::sin(0.1f * k) * 1.3f;
    const std::uint8_t m = v.update(k % 17 == 0 ? std::numeric_limits<float>::quiet_NaN() : u);
    EXPECT_FALSE((m & dr::onoff::p_to_a) && (m & dr::onoff::a_to_r));
    EXPECT_FALSE((m & dr::onoff::p_to_b) && (m & dr::onoff::b_to_r));
  }
}
