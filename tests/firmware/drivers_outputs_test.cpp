// Valve DAC scaling and pressure ADC conversion (the on/off valve modulator:
// onoff_modulator_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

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
