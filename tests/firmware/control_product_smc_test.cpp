// The product sliding mode law (firmware/control/product_smc.hpp) and its parts: the
// nominal axis model, the gain schedule, the end-game, and its place in the law bank.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "firmware/control/law_bank.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/smc_aim.hpp"
#include "firmware/control/smc_braking.hpp"
#include "firmware/control/smc_endgame.hpp"
#include "firmware/control/smc_fine_pulse.hpp"
#include "firmware/control/smc_hold_relief.hpp"
#include "firmware/control/smc_schedule.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace {

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::reading;

TEST(ProductSmcModel, Dsnu25MidStrokeMatchesTheTwinFigures) {
  // docs/control.md: about 55 rad/s with 1.2 kg at mid-stroke, about 6 m/s per unit command.
  c::PneumaticAxisModel<float> m;
  m.moving_mass_kg = 1.2f;
  const auto op = c::operating_point(m, 0.1f);
  EXPECT_NEAR(op.natural_frequency_rad_s, 57.0f, 6.0f);
  EXPECT_NEAR(op.velocity_gain_m_s, 7.0f, 1.5f);
}

TEST(ProductSmcModel, StifferNearTheEndsSofterWithPayloadStifferWithSupply) {
  c::PneumaticAxisModel<float> m;
  const float mid = c::operating_point(m, 0.1f).natural_frequency_rad_s;
  EXPECT_GT(c::operating_point(m, 0.005f).natural_frequency_rad_s, 1.4f * mid);
  EXPECT_GT(c::operating_point(m, 0.195f).natural_frequency_rad_s, 1.4f * mid);
  // Outside the stroke the model is clamped to its ends (a reading past an end stop).
  EXPECT_EQ(c::operating_point(m, -1.0f).stiffness_n_per_m,
            c::operating_point(m, 0.0f).stiffness_n_per_m);
  c::PneumaticAxisModel<float> heavy = m;
  heavy.moving_mass_kg = 4.0f * m.moving_mass_kg;
  EXPECT_NEAR(c::operating_point(heavy, 0.1f).natural_frequency_rad_s, mid / 2.0f, 1e-3f * mid);
  c::PneumaticAxisModel<float> low = m;
  low.supply_pa = 5.013e5f;
  EXPECT_LT(c::operating_point(low, 0.1f).stiffness_n_per_m,
            c::operating_point(m, 0.1f).stiffness_n_per_m);
}

TEST(ProductSmcModel, ValidRefusesNonsense) {
  c::PneumaticAxisModel<float> m;
  EXPECT_TRUE(c::valid(m));
  auto bad = m;
  bad.rod_m = bad.bore_m;
  EXPECT_FALSE(c::valid(bad));
  bad = m;
  bad.supply_pa = bad.atmospheric_pa;
  EXPECT_FALSE(c::valid(bad));
  bad = m;
  bad.moving_mass_kg = 0.0f;
  EXPECT_FALSE(c::valid(bad));
}

TEST(ProductSmcSchedule, FollowsThePositionOnlyWhenEnabled) {
  c::PneumaticAxisModel<float> m;
  m.moving_mass_kg = 5.0f;
  c::ScheduleParams<float> on;
  on.bandwidth_ratio = 0.5f;  // within [lambda_min, lambda_max] at both positions
  const auto near_end = c::scheduled_gains(on, m, 0.01f);
  const auto middle = c::scheduled_gains(on, m, 0.1f);
  EXPECT_GT(near_end.lambda_per_s, 1.3f * middle.lambda_per_s);
  EXPECT_NEAR(middle.lambda_per_s, on.bandwidth_ratio * middle.natural_frequency_rad_s, 1e-3f);
  c::ScheduleParams<float> off = on;
  off.enabled = false;
  EXPECT_EQ(c::scheduled_gains(off, m, 0.01f).lambda_per_s,
            c::scheduled_gains(off, m, 0.19f).lambda_per_s);
  EXPECT_EQ(c::scheduled_gains(off, m, 0.01f).lambda_per_s, middle.lambda_per_s);
}

TEST(ProductSmcEndgame, HoldsOnTheCountAndLeavesBeyondTheExitBand) {
  c::EndgameParams<float> p;
  c::Endgame<float> g;
  g.update(p, true, 0.0f, 0.0f, 0.002f);
  EXPECT_TRUE(g.holding());
  g.update(p, true, 1.1f * p.count_m, 0.0f, 0.002f);  // just over one count: still holding
  EXPECT_TRUE(g.holding());
  g.update(p, true, 1.3f * p.count_m, 0.0f, 0.002f);
  EXPECT_FALSE(g.holding());
  g.update(p, false, 0.0f, 0.0f, 0.002f);  // a moving demand never holds
  EXPECT_FALSE(g.holding());
}

TEST(ProductSmcEndgame, CreepGrowsTowardsTheTargetAndIsTakenBackOnBreakaway) {
  c::EndgameParams<float> p;
  c::Endgame<float> g;
  const float e = 5 * p.count_m;
  for (int i = 0; i < 50; ++i) g.update(p, true, e, 0.0f, 0.002f);
  EXPECT_NEAR(g.creep(), 50 * 0.002f * p.creep_rate_per_s, 1e-6f);
  g.update(p, true, e, 2.0f * p.rest_speed_m_s, 0.002f);  // breaks away towards the target
  EXPECT_EQ(g.creep(), 0.0f);
  for (int i = 0; i < 10; ++i) g.update(p, true, -e, 0.0f, 0.002f);
  EXPECT_LT(g.creep(), 0.0f);  // the other side: the other direction
  for (int i = 0; i < 100000; ++i) g.update(p, true, -e, 0.0f, 0.002f);
  EXPECT_GE(g.creep(), -p.creep_max);
  g.update(p, true, 2.0f * p.near_band_m, 0.0f, 0.002f);  // far: no creep
  EXPECT_EQ(g.creep(), 0.0f);
}

TEST(ProductSmc, HoldGivesTheClosedCentre) {
  // 0.4 counts short: on the count. The surface and the overlap compensation would still
  // ask for a (small) command; the hold gives exactly the closed centre.
  c::ProductSmc<float> law;
  EXPECT_EQ(law.update(reading(0.1f, 0.100004f)), 0.0f);
  EXPECT_TRUE(law.signals().holding);
  c::ProductSmc<float> no_endgame;
  no_endgame.params().endgame.enabled = false;
  EXPECT_NE(no_endgame.update(reading(0.1f, 0.100004f)), 0.0f);
}

TEST(ProductSmc, HoldsOnlyOnTheCountsThatLeaveThePistonWithinOneCount) {
  // An incremental encoder counts floor(x/count): reading the target, or one count below
  // it, the piston is within one count of the target; reading one count above, it is one
  // to two counts off. The law holds on the first two and corrects the third, also after
  // it has held on the target and the piston has crept up by a count.
  const float count = 10e-6f;
  const float target = 0.1f;
  c::ProductSmc<float> below;
  below.update(reading(target - count, target));
  EXPECT_TRUE(below.signals().holding);
  c::ProductSmc<float> law;
  law.params().fine.enabled = false;  // the continuous correction (the pulses: below)
  law.update(reading(target, target));
  EXPECT_TRUE(law.signals().holding);
  const float u = law.update(reading(target + count, target));
  EXPECT_FALSE(law.signals().holding);
  EXPECT_LT(u, 0.0f);
}

TEST(ProductSmc, OverlapIsCompensatedForASmallError) {
  // The continuous command (the pulse fine positioning would take over at rest).
  c::ProductSmc<float> law;
  law.params().fine.enabled = false;
  // 0.8 mm short, at rest: beyond the overlap, towards the target (the surface alone asks
  // for a command inside it).
  const float u = law.update(reading(0.1f, 0.1008f));
  EXPECT_GT(u, law.params().model.valve_overlap * 0.99f);
  c::ProductSmc<float> back;
  back.params().fine.enabled = false;
  EXPECT_LT(back.update(reading(0.1f, 0.0992f)), -back.params().model.valve_overlap * 0.99f);
  c::ProductSmc<float> none;
  none.params().overlap_scale = 0.0f;
  none.params().endgame.enabled = false;
  EXPECT_LT(std::fabs(none.update(reading(0.1f, 0.1008f))),
            none.params().model.valve_overlap);  // inside the overlap: no air flows
}

TEST(ProductSmc, FeedForwardGivesTheDemandSpeedThroughTheValveGain) {
  auto run = [](bool ff) {
    c::ProductSmc<float> law;
    law.params().feedforward = ff;
    law.params().overlap_scale = 0.0f;
    ControlInput<float> in = reading(0.1f, 0.1f);
    in.y_d_dot_m_s = 0.1f;
    return law.update(in);
  };
  c::ProductSmcParams<float> p;
  const float kv = c::operating_point(p.model, 0.1f).velocity_gain_m_s;
  // Without feed-forward the same demand speed is only a speed error of the surface.
  EXPECT_NEAR(run(true) - run(false), 0.1f / kv, 1e-4f);
}

TEST(ProductSmc, ReachingGainIsBoundedByTheAirSpringFrequency) {
  // The same speed error on a light axis (w_n high: the bound acts) and a heavy one (w_n
  // low: the full k_s): the reaching command is k_s*s/K_v with k_s*w_n <= the bound.
  auto reaching = [](float mass_kg, float bandwidth_rad_s) {
    c::ProductSmc<float> law;
    law.params().model.moving_mass_kg = mass_kg;
    law.params().reaching_bandwidth_rad_s = bandwidth_rad_s;
    ControlInput<float> in = reading(0.1f, 0.1f);
    in.y_d_dot_m_s = 0.1f;
    law.update(in);
    return law.signals().u_smc;
  };
  c::ProductSmcParams<float> p;
  p.model.moving_mass_kg = 0.2f;
  const auto light = c::operating_point(p.model, 0.1f);
  ASSERT_GT(p.reaching_gain * light.natural_frequency_rad_s, 300.0f);
  // (1e-3 relative: the law takes K_v at the middle of the reading's count, not at 0.1 m.)
  const float bounded = 300.0f / light.natural_frequency_rad_s * 0.1f / light.velocity_gain_m_s;
  EXPECT_NEAR(reaching(0.2f, 300.0f), bounded, 1e-3f * bounded);
  const float full_light = p.reaching_gain * 0.1f / light.velocity_gain_m_s;
  EXPECT_NEAR(reaching(0.2f, 0.0f), full_light, 1e-3f * full_light);
  p.model.moving_mass_kg = 10.0f;
  const auto heavy = c::operating_point(p.model, 0.1f);
  ASSERT_LT(p.reaching_gain * heavy.natural_frequency_rad_s, 300.0f);
  const float full_heavy = p.reaching_gain * 0.1f / heavy.velocity_gain_m_s;
  EXPECT_NEAR(reaching(10.0f, 300.0f), full_heavy, 1e-3f * full_heavy);
}

TEST(ProductSmcSchedule, RolloffFactorFallsAsTheSquareAboveItsFrequency) {
  c::ScheduleParams<float> p;
  p.rolloff_rad_s = 150.0f;
  EXPECT_EQ(c::rolloff_factor(p, 100.0f), 1.0f);
  EXPECT_EQ(c::rolloff_factor(p, 150.0f), 1.0f);
  EXPECT_NEAR(c::rolloff_factor(p, 300.0f), 0.25f, 1e-6f);
  p.rolloff_rad_s = 0.0f;
  EXPECT_EQ(c::rolloff_factor(p, 300.0f), 1.0f);
  EXPECT_TRUE(c::valid(p));
  p.rolloff_rad_s = -1.0f;
  EXPECT_FALSE(c::valid(p));
}

TEST(ProductSmc, RolloffLowersTheSpeedGainAtAStiffAirSpringAndKeepsThePositionGain) {
  // A light axis near its cap end (w_n above the roll-off): a speed error gets the rolled-off
  // k_s, a position error the same command as without the roll-off (lambda raised).
  auto u_smc = [](float rolloff_rad_s, float y_d_m, float y_d_dot_m_s) {
    c::ProductSmc<float> law;
    law.params().model.moving_mass_kg = 0.2f;
    law.params().schedule.rolloff_rad_s = rolloff_rad_s;
    ControlInput<float> in = reading(0.01f, y_d_m);
    in.y_d_dot_m_s = y_d_dot_m_s;
    law.update(in);
    return law.signals().u_smc;
  };
  c::ProductSmcParams<float> p;
  p.model.moving_mass_kg = 0.2f;
  const float wn = c::operating_point(p.model, 0.01f).natural_frequency_rad_s;
  ASSERT_GT(wn, 200.0f);
  const float factor = (150.0f / wn) * (150.0f / wn);
  const float speed_full = u_smc(0.0f, 0.01f, 0.1f);
  ASSERT_GT(speed_full, 0.0f);
  EXPECT_NEAR(u_smc(150.0f, 0.01f, 0.1f), factor * speed_full, 1e-3f * speed_full);
  const float position_full = u_smc(0.0f, 0.01f + 2e-5f, 0.0f);
  ASSERT_GT(position_full, 0.0f);
  EXPECT_NEAR(u_smc(150.0f, 0.01f + 2e-5f, 0.0f), position_full, 1e-3f * position_full);
}

TEST(ProductSmc, LawBankRunsItAndRefusesBadParameters) {
  c::LawBank<float> bank;
  bank.select(c::LawKind::product_smc);
  EXPECT_EQ(bank.selected(), c::LawKind::product_smc);
  c::LawChoice k{};
  ASSERT_TRUE(c::law_from_name("product_smc", k));
  EXPECT_EQ(k.kind, c::LawKind::product_smc);
  EXPECT_STREQ(c::law_name(c::LawKind::product_smc), "product_smc");
  ControlInput<float> in = reading(0.1f, 0.105f);
  c::ProductSmc<float> alone;
  EXPECT_EQ(bank.update(in), alone.update(in));
  bank.params().product_smc.model.moving_mass_kg = -1.0f;
  EXPECT_EQ(bank.update(in), 0.0f);
  EXPECT_FALSE(bank.params_ok());
}

TEST(ProductSmc, BoundedForRandomInputs) {
  c::ProductSmc<float> law;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    ControlInput<float> in;
    in.y_m = 0.1f + 0.2f * d(rng);
    in.y_d_m = 0.1f + 0.2f * d(rng);
    in.y_d_dot_m_s = 2.0f * d(rng);
    in.y_d_ddot_m_s2 = 50.0f * d(rng);
    in.e_m = in.y_d_m - in.y_m;
    const float u = law.update(in);
    ASSERT_TRUE(std::isfinite(u));
    ASSERT_LE(std::fabs(u), law.params().u_max);
  }
}

TEST(ProductSmcBraking, StoppingSpeedFollowsTheBrakingChamberAndTheReactionTime) {
  c::PneumaticAxisModel<float> m;  // dsnu25: A_a 4.91 cm^2, A_b 4.12 cm^2, 0.2 kg
  c::BrakingParams<float> p;
  p.reaction_periods = 0.0f;
  const float kPi = 3.14159265f;
  const float area_b = kPi * (0.025f * 0.025f - 0.01f * 0.01f) / 4.0f;
  const float a_plus = p.decel_fraction * (m.supply_pa - m.atmospheric_pa) * area_b / 0.2f;
  // Without a reaction time: v^2 = 2 a |e|, towards +x braked by the rod side (smaller).
  EXPECT_NEAR(c::stopping_speed_m_s(p, m, 0.001f, 100.0f), std::sqrt(2.0f * a_plus * 0.001f),
              1e-4f);
  EXPECT_GT(c::stopping_speed_m_s(p, m, -0.001f, 100.0f),
            c::stopping_speed_m_s(p, m, 0.001f, 100.0f));
  // A reaction time lowers it: v t_r + v^2 / (2 a) = |e|.
  p.reaction_periods = 1.0f;
  const float v = c::stopping_speed_m_s(p, m, 0.001f, 100.0f);
  EXPECT_NEAR(v * 0.01f + v * v / (2.0f * a_plus), 0.001f, 1e-6f);
  p.enabled = false;
  EXPECT_TRUE(std::isinf(c::stopping_speed_m_s(p, m, 0.001f, 100.0f)));
}

TEST(ProductSmcEndgame, BreakawayBrakeActsOnlyWhileMovingNearTheTargetAfterTheProfile) {
  c::EndgameParams<float> p;
  c::Endgame<float> g;
  g.update(p, true, 0.0005f, 0.01f, 0.002f);  // 0.5 mm short, moving at 10 mm/s
  EXPECT_TRUE(g.braking());
  g.update(p, true, 0.0005f, 0.0f, 0.002f);  // at rest: the creep acts instead
  EXPECT_FALSE(g.braking());
  g.update(p, false, 0.0005f, 0.01f, 0.002f);  // the profile still runs
  EXPECT_FALSE(g.braking());
  g.update(p, true, 0.005f, 0.01f, 0.002f);  // beyond near_band
  EXPECT_FALSE(g.braking());
  p.breakaway_brake_gain = 0.0f;
  g.update(p, true, 0.0005f, 0.01f, 0.002f);
  EXPECT_FALSE(g.braking());
}

TEST(ProductSmcEndgame, BreakawayBrakeActsAboveItsOwnSpeedBelowTheRestSpeed) {
  // 0.5 mm short after the profile, moving at 1.8 mm/s: between the brake's speed (1.5 mm/s)
  // and the rest speed (2 mm/s). The brake acts; at 1.2 mm/s it does not; with its speed set
  // to the rest speed it does not at 1.8 mm/s either.
  c::EndgameParams<float> p;
  ASSERT_LT(p.brake_speed_m_s, p.rest_speed_m_s);
  c::Endgame<float> g;
  g.update(p, true, 0.0005f, 0.0018f, 0.002f);
  EXPECT_TRUE(g.braking());
  g.update(p, true, 0.0005f, 0.0012f, 0.002f);
  EXPECT_FALSE(g.braking());
  p.brake_speed_m_s = p.rest_speed_m_s;
  g.update(p, true, 0.0005f, 0.0018f, 0.002f);
  EXPECT_FALSE(g.braking());
}

TEST(ProductSmcEndgame, TheBrakesOwnSpeedIsForASensorWhoseCountInATickOutrunsTheRestSpeed) {
  // 0.01 mm in 2 ms is 5 mm/s, above the rest speed's 2: the brake speed. 1 um in 2 ms is
  // 0.5 mm/s: the rest speed, and the breakaway brake leaves a piston at 1.8 mm/s alone.
  c::EndgameParams<float> p;
  EXPECT_EQ(c::brake_speed_m_s(p, 0.002f), p.brake_speed_m_s);
  p.count_m = 1e-6f;
  EXPECT_EQ(c::brake_speed_m_s(p, 0.002f), p.rest_speed_m_s);
  c::Endgame<float> g;
  g.update(p, true, 0.0005f, 0.0018f, 0.002f);
  EXPECT_FALSE(g.braking());
  g.update(p, true, 0.0005f, 0.0025f, 0.002f);
  EXPECT_TRUE(g.braking());
  // No tick: the rest speed.
  p.count_m = 10e-6f;
  EXPECT_EQ(c::brake_speed_m_s(p, 0.0f), p.rest_speed_m_s);
}

// The pulse part as these tests run it: a pulse pair (push and as long back), 30 ms settle,
// growing also when it moved less than half the error; the defaults differ (docs/control.md).
c::FinePulseParams<float> pair_params() {
  c::FinePulseParams<float> p;
  p.enabled = true;
  p.band_counts = 1000.0f;
  p.pulse_s = 0.004f;
  p.pull_ratio = 1.0f;
  p.settle_s = 0.03f;
  p.amplitude_start = 0.03f;
  p.amplitude_min = 0.005f;
  p.grow = 1.4f;
  p.aim = 0.5f;
  p.shrink = 0.6f;
  return p;
}

// One tick of the pulse part at rest with the error e_m (2 ms ticks, 10 um counts).
float tick(c::FinePulse<float>& f, const c::FinePulseParams<float>& p, float e_m) {
  f.update(p, e_m, 0.0f, 10e-6f, 0.002f, 0.002f);
  return f.command();
}

// Ticks until the next push starts (at most 1000): its command.
float next_push(c::FinePulse<float>& f, const c::FinePulseParams<float>& p, float e_m) {
  for (int i = 0; i < 1000; ++i) {
    const float u = tick(f, p, e_m);
    if (u != 0.0f) return u;
  }
  return 0.0f;
}

// Ticks through the rest of the pulse pair.
void finish_pulse(c::FinePulse<float>& f, const c::FinePulseParams<float>& p, float e_m) {
  for (int i = 0; i < 1000 && f.pulsing(); ++i) tick(f, p, e_m);
}

TEST(ProductSmcFinePulse, PushThenPullOfEqualLengthAfterTheSettleTime) {
  const c::FinePulseParams<float> p = pair_params();  // 4 ms halves, 30 ms settle, 2 ms ticks
  c::FinePulse<float> f;
  std::vector<float> u;
  for (int i = 0; i < 30; ++i) u.push_back(tick(f, p, 5e-5f));
  // 15 ticks at rest (30 ms) with the valve at its centre (the 15th starts the push), 2
  // ticks towards the target and 2 back, then the centre again while the piston settles.
  for (int i = 0; i < 14; ++i) EXPECT_EQ(u[i], 0.0f) << i;
  EXPECT_FLOAT_EQ(u[14], p.amplitude_start);
  EXPECT_FLOAT_EQ(u[15], p.amplitude_start);
  EXPECT_FLOAT_EQ(u[16], -p.amplitude_start);
  EXPECT_FLOAT_EQ(u[17], -p.amplitude_start);
  for (int i = 18; i < 30; ++i) EXPECT_EQ(u[i], 0.0f) << i;
  // Towards -x for a negative error.
  c::FinePulse<float> g;
  EXPECT_FLOAT_EQ(next_push(g, p, -5e-5f), -p.amplitude_start);
  // A moving piston delays the pulse: the settle time counts at rest only.
  c::FinePulse<float> h;
  for (int i = 0; i < 100; ++i) {
    h.update(p, 5e-5f, 0.01f, 10e-6f, 0.002f, 0.002f);
    EXPECT_EQ(h.command(), 0.0f);
  }
}

TEST(ProductSmcFinePulse, AmplitudeGrowsWhenStuckAndShrinksAfterAnOvershoot) {
  const c::FinePulseParams<float> p = pair_params();
  c::FinePulse<float> f;
  EXPECT_FLOAT_EQ(next_push(f, p, 5e-5f), p.amplitude_start);
  finish_pulse(f, p, 5e-5f);  // the piston did not move: the next pulse is larger
  const float grown = p.amplitude_start * p.grow;
  EXPECT_FLOAT_EQ(next_push(f, p, 5e-5f), grown);
  finish_pulse(f, p, -3e-5f);  // that one carried it 3 counts past: smaller, and back
  EXPECT_FLOAT_EQ(next_push(f, p, -3e-5f), -grown * p.shrink);
  // Moved most of the way (3 counts past -> 0.8 counts short): kept.
  finish_pulse(f, p, 8e-6f);
  EXPECT_FLOAT_EQ(next_push(f, p, 8e-6f), grown * p.shrink);
  // Bounded by amplitude_max however long it stays stuck.
  for (int i = 0; i < 40; ++i) {
    finish_pulse(f, p, 5e-5f);
    next_push(f, p, 5e-5f);
  }
  EXPECT_FLOAT_EQ(f.amplitude(), p.amplitude_max);
  f.reset();
  EXPECT_FLOAT_EQ(next_push(f, p, 5e-5f), p.amplitude_start);
}

TEST(ProductSmc, FinePulsesTakeTheLastCountsAtRestAfterTheProfile) {
  // 5 counts short, at rest, the profile ended: the valve stays closed while the piston
  // settles, then a pulse beyond the overlap towards the target and one as long back.
  c::ProductSmc<float> law;
  law.params().fine = pair_params();
  const float overlap = law.params().model.valve_overlap;
  const float amplitude = law.params().fine.amplitude_start;
  std::vector<float> u;
  for (int i = 0; i < 20; ++i) {
    u.push_back(law.update(reading(0.1f, 0.10005f)));
    EXPECT_TRUE(law.signals().fine);
  }
  EXPECT_EQ(u[0], 0.0f);
  EXPECT_NEAR(u[14], overlap + amplitude, 1e-6f);
  EXPECT_NEAR(u[16], -(overlap + amplitude), 1e-6f);
  EXPECT_EQ(u[19], 0.0f);
  // On the count the hold wins; beyond near_band, or while the profile runs, the line acts.
  c::ProductSmc<float> held;
  held.params().fine = pair_params();
  held.update(reading(0.1f, 0.1f));
  EXPECT_FALSE(held.signals().fine);
  c::ProductSmc<float> far;
  far.params().fine = pair_params();
  far.update(reading(0.1f, 0.105f));
  EXPECT_FALSE(far.signals().fine);
  c::ProductSmc<float> running;
  running.params().fine = pair_params();
  ControlInput<float> in = reading(0.1f, 0.10005f);
  in.y_d_dot_m_s = 0.01f;
  running.update(in);
  EXPECT_FALSE(running.signals().fine);
  // Switched off: the end-game's continuous creep from the first tick.
  c::ProductSmc<float> off;
  off.params().fine = pair_params();
  off.params().fine.enabled = false;
  EXPECT_GT(off.update(reading(0.1f, 0.10005f)), 0.0f);
  EXPECT_FALSE(off.signals().fine);
}

TEST(ProductSmc, FinePulsesActOnlyWithinTheirBand) {
  // The defaults: within 1.5 counts (the reading one count above the target) the pulses,
  // beyond it the creep. And off by default.
  c::ProductSmcParams<float> p;
  EXPECT_FALSE(p.fine.enabled);
  p.fine.enabled = true;
  c::ProductSmc<float> near(p);
  near.update(reading(0.100005f, 0.1f));  // one count off, within the band
  EXPECT_TRUE(near.signals().fine);
  c::ProductSmc<float> beyond(p);
  beyond.update(reading(0.10003f, 0.1f));
  EXPECT_FALSE(beyond.signals().fine);
}

}  // namespace

TEST(ProductSmcHoldRelief, TakesBackItsFractionOfTheCommandSentAtRest) {
  c::HoldReliefParams<float> p;
  p.enabled = true;
  p.fraction = 0.5f;
  p.amplitude = 0.05f;
  c::HoldRelief<float> r;
  const float overlap = 0.015f;
  const float dt = 0.002f;
  // 0.2 s at rest at 0.02 beyond the overlap towards +x: 0.004 command-seconds built.
  for (int i = 0; i < 100; ++i) r.track(overlap + 0.02f, overlap, true, dt);
  EXPECT_NEAR(r.built(), 0.004f, 1e-6f);
  r.start(p);
  // Half of it back at 0.05: 20 ticks at -0.05, then nothing.
  float sent = 0;
  int ticks = 0;
  for (int i = 0; i < 100; ++i) {
    const float u = r.command(p, dt);
    EXPECT_LE(u, 0.0f);
    EXPECT_GE(u, -p.amplitude);
    if (u != 0.0f) ++ticks;
    sent += u * dt;
  }
  EXPECT_NEAR(sent, -0.002f, 1e-6f);
  EXPECT_NEAR(ticks, 20, 1);  // the float remainder may take one more tick
  EXPECT_FALSE(r.relieving());
  // Inside the overlap nothing flows: nothing is built; a move starts the count again.
  r.track(0.5f * overlap, overlap, true, dt);
  EXPECT_EQ(r.built(), 0.0f);
  r.track(-(overlap + 0.01f), overlap, true, dt);
  EXPECT_LT(r.built(), 0.0f);
  r.track(-(overlap + 0.01f), overlap, false, dt);
  EXPECT_EQ(r.built(), 0.0f);
  // Off: the hold starts with nothing to take back.
  for (int i = 0; i < 100; ++i) r.track(overlap + 0.02f, overlap, true, dt);
  p.enabled = false;
  r.start(p);
  EXPECT_EQ(r.command(p, dt), 0.0f);
}

TEST(ProductSmc, HoldReliefReversesTheCreepWhenTheHoldBegins) {
  // 5 counts short at rest after the profile: the creep pushes towards +x for 0.2 s; then
  // the reading is on the target. The hold starts with a command the other way (beyond the
  // overlap), and ends at the closed centre. Relief off (the default): the closed centre
  // at once.
  EXPECT_FALSE(c::ProductSmcParams<float>{}.relief.enabled);
  for (const bool enabled : {true, false}) {
    c::ProductSmc<float> law;
    law.params().relief.enabled = enabled;
    // The reading's 5-count step onto the target reads as motion: the hold brake (on by
    // default) would answer it first; this test is about the relief.
    law.params().hold_brake_gain = 0.0f;
    for (int i = 0; i < 100; ++i) EXPECT_GT(law.update(reading(0.1f, 0.10005f)), 0.0f);
    const float first = law.update(reading(0.10005f, 0.10005f));
    EXPECT_TRUE(law.signals().holding);
    if (enabled) {
      EXPECT_LT(first, -law.params().model.valve_overlap);
      EXPECT_TRUE(law.signals().relieving);
    } else {
      EXPECT_EQ(first, 0.0f);
    }
    float last = first;
    for (int i = 0; i < 500; ++i) last = law.update(reading(0.10005f, 0.10005f));
    EXPECT_EQ(last, 0.0f);
    EXPECT_FALSE(law.signals().relieving);
  }
}

// Readings of a piston that moves at v_m_s from y0_m, one per 2 ms tick, against a demand
// at rest on y_d_m (after the profile) or moving at y_d_dot_m_s (during it); returns the
// last command.
float run_readings(c::ProductSmc<float>& law, float y0_m, float v_m_s, float y_d_m, int ticks,
                   float y_d_dot_m_s = 0.0f) {
  float u = 0.0f;
  for (int k = 0; k < ticks; ++k) {
    ControlInput<float> in = reading(y0_m + v_m_s * 0.002f * static_cast<float>(k),
                                     y_d_m + y_d_dot_m_s * 0.002f * static_cast<float>(k));
    in.y_d_dot_m_s = y_d_dot_m_s;
    u = law.update(in);
  }
  return u;
}

TEST(ProductSmc, HoldBrakeOpposesAPistonThatMovesInTheHold) {
  // Held on the target count, then the reading drops one count (still inside the exit
  // band): with the brake the valve pushes back towards +x; without it, the closed centre.
  for (const float gain : {0.0f, 1.0f}) {
    c::ProductSmc<float> law;
    law.params().hold_brake_gain = gain;
    run_readings(law, 0.1f, 0.0f, 0.100004f, 20);
    ASSERT_TRUE(law.signals().holding);
    const float u = law.update(reading(0.09999f, 0.100004f));
    EXPECT_TRUE(law.signals().holding);
    if (gain == 0.0f)
      EXPECT_EQ(u, 0.0f);
    else
      EXPECT_GT(u, 0.0f);
  }
}

TEST(ProductSmc, HoldBrakeLetsGoAtTheBrakeSpeed) {
  // Held on the target count, the reading drops one count and stays there: the filter reads
  // the step as a burst of speed that decays, and the brake pushes back while the estimate
  // is above the end-game's brake speed. At 1.5 mm/s it acts on more ticks than at the rest
  // speed's 2 mm/s (the trim, which also pushes back at rest, off).
  auto braked_ticks = [](float brake_speed_m_s) {
    c::ProductSmc<float> law;
    law.params().hold_trim.enabled = false;
    law.params().endgame.brake_speed_m_s = brake_speed_m_s;
    run_readings(law, 0.1f, 0.0f, 0.100004f, 20);
    int ticks = 0;
    for (int k = 0; k < 50; ++k) {
      if (law.update(reading(0.09999f, 0.100004f)) > 0.0f) ++ticks;
      EXPECT_TRUE(law.signals().holding);
    }
    return ticks;
  };
  const int at_rest_speed = braked_ticks(0.002f);
  EXPECT_GT(at_rest_speed, 0);
  EXPECT_GT(braked_ticks(0.0015f), at_rest_speed);
}

TEST(ProductSmc, OverrunBrakeActsOnAPistonThatRunsAheadOfTheProfile) {
  // A +x profile at 10 mm/s; the piston is 0.3 mm ahead and runs at 50 mm/s: the brake asks
  // for more reverse command. A piston behind the demand, slower than it, is not braked.
  auto command = [](float gain, float ahead_m, float v_m_s) {
    c::ProductSmc<float> law;
    law.params().overrun_brake_gain = gain;
    return run_readings(law, 0.1f + ahead_m, v_m_s, 0.1f, 10, 0.01f);
  };
  EXPECT_LT(command(2.0f, 0.0003f, 0.05f), command(0.0f, 0.0003f, 0.05f) - 1e-3f);
  EXPECT_EQ(command(2.0f, -0.0003f, 0.005f), command(0.0f, -0.0003f, 0.005f));
}

TEST(ProductSmcAim, AimsPastTheTargetUntilThePistonGetsThere) {
  c::AimParams<float> p;
  p.aim_counts = 5.0f;
  p.rest_s = 0.049f;  // 24.5 ticks
  c::AimPast<float> aim;
  const float count = 10e-6f, rest = 0.002f, dt = 0.002f;
  aim.update(p, 0.01f, false, 0.001f, 0.01f, rest, dt);  // a +x move runs
  EXPECT_FLOAT_EQ(aim.offset_m(p, count), 50e-6f);
  aim.update(p, 0.0f, true, 0.0002f, 0.005f, rest, dt);  // the profile ended, still short
  EXPECT_FLOAT_EQ(aim.offset_m(p, count), 50e-6f);
  aim.update(p, 0.0f, true, -1e-6f, 0.005f, rest, dt);  // past the target: the aim ends
  EXPECT_EQ(aim.offset_m(p, count), 0.0f);
  // A -x move that stops short: the aim ends after rest_s at rest.
  aim.update(p, -0.01f, false, -0.001f, -0.01f, rest, dt);
  EXPECT_FLOAT_EQ(aim.offset_m(p, count), -50e-6f);
  for (int k = 0; k < 24; ++k) aim.update(p, 0.0f, true, -0.0003f, 0.0f, rest, dt);
  EXPECT_FLOAT_EQ(aim.offset_m(p, count), -50e-6f);
  aim.update(p, 0.0f, true, -0.0003f, 0.0f, rest, dt);
  EXPECT_EQ(aim.offset_m(p, count), 0.0f);
  p.aim_counts = 0.0f;  // off
  aim.update(p, 0.01f, false, 0.001f, 0.01f, rest, dt);
  EXPECT_EQ(aim.offset_m(p, count), 0.0f);
}
