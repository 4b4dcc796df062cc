// The on/off valve modulator (firmware/drivers/onoff_modulator.hpp): directions, duty,
// minimum pulse and gap, the dead zone, the period latch, the five modes of the multimode
// scheme and their choice of the slow valve, and the unit's actuate stage driving it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/drivers/onoff_modulator.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace dr = servopneu::fw::drivers;
namespace onoff = dr::onoff;
using Modulator = dr::OnOffModulator<float>;
using Config = dr::OnOffModulatorConfig<float>;

constexpr std::uint32_t kTickUs = 2000;

Config pwm(std::int32_t period, std::int32_t min_pulse_ticks, float dead_zone = 0.02f) {
  Config c;
  c.scheme = dr::OnOffScheme::pwm;
  c.period_ticks = period;
  c.min_pulse_us = min_pulse_ticks * static_cast<std::int32_t>(kTickUs);
  c.dead_zone = dead_zone;
  return c;
}

Config multimode(std::int32_t period, std::int32_t min_pulse_ticks, float slow = 0.5f) {
  Config c = pwm(period, min_pulse_ticks);
  c.scheme = dr::OnOffScheme::multimode;
  c.slow_fraction = slow;
  return c;
}

Modulator make(const Config& c) {
  Modulator m;
  m.configure(c, kTickUs);
  return m;
}

// Ticks with any valve open for a constant command; every mask must be `expect` or hold.
std::uint32_t on_count(Modulator& v, float u, int ticks, std::uint8_t expect) {
  std::uint32_t on = 0;
  for (int k = 0; k < ticks; ++k) {
    const std::uint8_t m = v.update(u);
    EXPECT_TRUE(m == onoff::hold || m == expect) << int(m);
    on += m != onoff::hold;
  }
  return on;
}

// Mean number of open valves per tick (2 in a full mode, 1 in a slow mode): the flow.
double mean_open_valves(Modulator& v, float u, int ticks) {
  double open = 0;
  for (int k = 0; k < ticks; ++k) {
    const std::uint8_t m = v.update(u);
    for (int bit = 0; bit < 4; ++bit) open += (m >> bit) & 1u;
  }
  return open / ticks;
}

TEST(OnOffModulator, DirectionsAndFullCommand) {
  Modulator v = make(pwm(5, 1));
  EXPECT_EQ(on_count(v, 1.f, 20, onoff::extend), 20u);
  v.reset();
  EXPECT_EQ(on_count(v, -1.f, 20, onoff::retract), 20u);
  v.reset();
  EXPECT_EQ(on_count(v, 0.f, 20, onoff::hold), 0u);
  EXPECT_EQ(onoff::extend, 0b1001);
  EXPECT_EQ(onoff::retract, 0b0110);
}

TEST(OnOffModulator, PulseWidthMinimumPulseAndDeadZone) {
  Modulator v = make(pwm(5, 2));
  EXPECT_EQ(v.min_pulse_ticks(), 2);
  // -0.6 of 5 ticks: 3 on, 2 off, every period.
  const std::uint8_t want[] = {0b0110, 0b0110, 0b0110, 0, 0, 0b0110, 0b0110, 0b0110, 0, 0};
  for (std::uint8_t w : want) EXPECT_EQ(v.update(-0.6f), w);
  v.reset();
  EXPECT_EQ(on_count(v, 0.01f, 50, onoff::extend), 0u);  // dead zone
  // A minimum pulse that does not fill a tick rounds up to one tick (2.5 ms -> 2 ticks).
  Config c = pwm(5, 0);
  c.min_pulse_us = 2500;
  EXPECT_EQ(make(c).min_pulse_ticks(), 2);
}

// Every pulse and every gap between pulses at least the minimum pulse, and the mean duty
// still |u|: 0.15 and 0.25 of 5 ticks (0.75, 1.25 ticks) are shorter than the 2-tick
// minimum, 0.85 leaves a 0.75-tick gap; what one period cannot execute the next ones do.
TEST(OnOffModulator, MinimumPulseAndGapWithTheMeanDutyKept) {
  for (float u : {0.15f, 0.25f, 0.5f, 0.85f, 0.95f}) {
    Modulator v = make(pwm(5, 2));
    int run = 0;
    std::uint8_t last = 0xFF;
    bool first = true;
    std::uint32_t on = 0;
    constexpr int kTicks = 2000;
    for (int k = 0; k < kTicks; ++k) {
      const std::uint8_t m = v.update(u);
      ASSERT_TRUE(m == onoff::hold || m == onoff::extend) << int(m);
      on += m != onoff::hold;
      if (m == last) {
        ++run;
        continue;
      }
      // A pulse or gap ended (the first run of the sequence has no start to judge).
      if (last != 0xFF && !first) {
        EXPECT_GE(run, 2) << "u " << u << " at tick " << k;
      }
      first = last == 0xFF;
      last = m;
      run = 1;
    }
    EXPECT_NEAR(on / double(kTicks), u, 0.01) << u;
  }
}

TEST(OnOffModulator, CommandIsLatchedPerPeriod) {
  Modulator v = make(pwm(4, 1));
  EXPECT_EQ(v.update(0.5f), onoff::extend);  // the period starts: 2 on-ticks
  EXPECT_EQ(v.update(-1.f), onoff::extend);  // neither cut short nor reversed
  EXPECT_EQ(v.update(-1.f), 0);
  EXPECT_EQ(v.update(-1.f), 0);
  EXPECT_EQ(v.update(-1.f), onoff::retract);  // the next period
  v.reset();
  EXPECT_EQ(v.update(0.f), onoff::hold);  // a reset latches at once
}

TEST(OnOffModulator, MeanDutyFollowsTheCommand) {
  Modulator v = make(pwm(10, 2));
  for (float u : {0.03f, 0.08f, 0.2f, 0.37f, 0.5f, 0.81f}) {
    v.reset();
    const double duty = on_count(v, u, 1000, onoff::extend) / 1000.0;
    EXPECT_NEAR(duty, u, 0.01) << u;  // the carry keeps even a 0.3-tick wish
  }
}

TEST(OnOffModulator, MultimodePulsesOneValveNearZero) {
  Modulator v = make(multimode(10, 1));
  // 0.2 < slow_fraction 0.5: one valve only, 0.2 / 0.5 of the period, never both.
  std::uint32_t single = 0;
  for (int k = 0; k < 100; ++k) {
    const std::uint8_t m = v.update(0.2f);
    EXPECT_TRUE(m == onoff::hold || m == onoff::p_to_a || m == onoff::b_to_r) << int(m);
    single += m != onoff::hold;
  }
  EXPECT_EQ(single, 40u);
  // Without pressure sensors fill and exhaust alternate period by period.
  v.reset();
  const std::uint8_t first = v.update(-0.3f);
  for (int k = 1; k < 10; ++k) v.update(-0.3f);
  const std::uint8_t second = v.update(-0.3f);
  EXPECT_NE(first, second);
  EXPECT_TRUE((first | second) == onoff::retract) << int(first) << ' ' << int(second);
}

TEST(OnOffModulator, MultimodeMeanFlowFollowsTheCommand) {
  // The open valves per tick average 2 |u| in both schemes (2 valves at full command).
  for (const Config& c : {pwm(10, 1), multimode(10, 1)}) {
    Modulator v = make(c);
    for (float u : {-0.9f, -0.35f, 0.1f, 0.3f, 0.6f, 0.75f, 1.0f}) {
      v.reset();
      EXPECT_NEAR(mean_open_valves(v, u, 1000), 2 * std::fabs(u), 0.03)
          << u << " scheme " << int(c.scheme);
    }
  }
  // Above slow_fraction the slow valve stays open all period, the other one pulses.
  Modulator v = make(multimode(10, 1));
  EXPECT_EQ(v.update(0.75f), onoff::extend);
  EXPECT_EQ(v.primary_ticks(), 5);
  EXPECT_EQ(v.secondary_mode() & ~v.primary_mode(), 0);
  EXPECT_NE(v.secondary_mode(), onoff::hold);
}

TEST(OnOffModulator, MultimodeSlowValveByPressureHeadroom) {
  Modulator v = make(multimode(5, 1));
  dr::OnOffPressures<float> p{true, 2.0e5f, 6.5e5f, 7.0e5f, 1.0e5f};
  // Extending: A far below supply (5 bar of headroom) against B 5.5 bar above the
  // atmosphere: B exhausts.
  EXPECT_EQ(v.update(0.2f, p), onoff::b_to_r);
  v.reset();
  p.pb_pa = 3.0e5f;  // now filling A has more headroom
  EXPECT_EQ(v.update(0.2f, p), onoff::p_to_a);
  v.reset();
  // Retracting: B's headroom to supply 4 bar, A's to the atmosphere 1 bar: B fills.
  EXPECT_EQ(v.update(-0.2f, p), onoff::p_to_b);
}

TEST(OnOffModulator, NeverShortsAChamberAndNaNHolds) {
  for (const Config& c : {pwm(3, 1, 0.f), multimode(3, 1), multimode(7, 2, 0.3f)}) {
    Modulator v = make(c);
    for (int k = 0; k < 600; ++k) {
      const float u = std::sin(0.1f * k) * 1.3f;
      const std::uint8_t m = v.update(k % 17 == 0 ? std::numeric_limits<float>::quiet_NaN() : u);
      EXPECT_FALSE(onoff::shorts_a_chamber(m)) << int(m);
    }
    v.reset();
    EXPECT_EQ(v.update(std::numeric_limits<float>::quiet_NaN()), onoff::hold);
  }
}

// ---- the unit's actuate stage ---------------------------------------------------------------

using servopneu::test::UnitBench;

TEST(UnitOnOffActuator, PulsesTheValvesAndHoldsTheDacClosed) {
  UnitBench<> bench;
  auto p = bench.unit.parameters();
  p.actuator.kind = dr::ActuatorKind::onoff;
  p.actuator.onoff = pwm(5, 1);
  ASSERT_TRUE(bench.unit.set_parameters(p));
  ASSERT_TRUE(bench.enable());
  bench.move(bench.unit.snapshot().position_nm + 20'000'000);
  int extending = 0;
  for (int k = 0; k < 50; ++k) {
    bench.tick();
    const auto& s = bench.unit.snapshot();
    EXPECT_EQ(s.onoff_mask, bench.axis.onoff_mask);
    EXPECT_EQ(s.dac_code, 32768);  // the proportional output stays at its closed centre
    extending += s.onoff_mask == onoff::extend;
  }
  EXPECT_GT(extending, 10);
  // Shut down mid-pulse: the safe state closes every valve in the same tick.
  while (bench.unit.snapshot().onoff_mask == onoff::hold) bench.tick();
  bench.controlword(0x06);
  EXPECT_EQ(bench.unit.snapshot().onoff_mask, onoff::hold);
  EXPECT_EQ(bench.axis.onoff_mask, onoff::hold);
}

TEST(UnitOnOffActuator, TheProportionalValveKeepsTheOnOffValvesClosed) {
  UnitBench<> bench;
  bench.axis.onoff_mask = 0xFF;
  ASSERT_TRUE(bench.enable());
  bench.move(bench.unit.snapshot().position_nm + 20'000'000);
  bench.run_ms(20);
  EXPECT_EQ(bench.axis.onoff_mask, onoff::hold);
  EXPECT_NE(bench.unit.snapshot().dac_code, 32768);
}

}  // namespace
