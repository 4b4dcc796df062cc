// LawBank: dispatch equals the standalone laws, parameter edits take effect, bad
// parameters are refused at the valve, names round-trip, every law stays in [-1, 1].
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "firmware/control/law_bank.hpp"
#include "tests/firmware/control_test_plant.hpp"

namespace c = servopneu::fw::control;
using servopneu::fw::ControlInput;
using servopneu::test::TestPlant;
using servopneu::test::TestRandom;

namespace {

c::LawKind kind(std::size_t i) {
  return static_cast<c::LawKind>(i);
}

// A bank running law choice i (a sliding mode configuration with its preset, or a law).
template <typename Real>
void select_choice(c::LawBank<Real>& bank, std::size_t i) {
  const c::LawChoice choice = c::law_choice(i);
  if (choice.kind == c::LawKind::smc) {
    bank.params().smc_configuration = choice.smc;
    bank.params().smc = c::smc_preset<Real>(choice.smc);
  }
  bank.select(choice.kind);
}

// Drive a bank and a standalone law through the same closed loop; they must agree.
template <typename Law>
void expect_same_as_standalone(c::LawKind k, Law law) {
  c::LawBank<double> bank;
  bank.select(k);
  TestPlant plant_bank;
  TestPlant plant_law;
  for (int t = 0; t < 1500; ++t) {
    const double yd = t < 750 ? 0.05 : 0.02;
    const double u_bank = bank.update(plant_bank.input<double>(yd));
    const double u_law = law.update(plant_law.input<double>(yd));
    ASSERT_EQ(u_bank, u_law) << c::law_name(k) << " tick " << t;
    plant_bank.step(u_bank);
    plant_law.step(u_law);
  }
}

TEST(ControlLawBank, DispatchEqualsStandaloneLaws) {
  const c::LawParams<double> p;
  expect_same_as_standalone(c::LawKind::smc, c::SlidingModeController<double>(p.smc));
  expect_same_as_standalone(c::LawKind::pid, c::Pid<double>(p.pid));
  expect_same_as_standalone(c::LawKind::nonlinear_pid, c::NonlinearPid<double>(p.nonlinear_pid));
  expect_same_as_standalone(c::LawKind::pva, c::Pva<double>(p.pva));
  expect_same_as_standalone(c::LawKind::adaptive_str, c::AdaptiveStr<double>(p.adaptive_str));
  expect_same_as_standalone(c::LawKind::fuzzy_pd, c::FuzzyPd<double>(p.fuzzy_pd));
  expect_same_as_standalone(c::LawKind::neural_rbf, c::RbfCompensator<double>(p.neural_rbf));
}

TEST(ControlLawBank, TheSmcBlockStartsAsTheFig17_18Preset) {
  const c::LawParams<float> p;
  const auto preset = c::smc_preset<float>(c::SmcConfig::fig17_18);
  EXPECT_EQ(p.smc_configuration, c::SmcConfig::fig17_18);
  EXPECT_EQ(p.smc.reaching.kind, preset.reaching.kind);
  EXPECT_EQ(p.smc.surface.kind, preset.surface.kind);
  EXPECT_EQ(p.smc.accel.enabled, preset.accel.enabled);
  EXPECT_EQ(p.smc.pulse.enabled, preset.pulse.enabled);
}

TEST(ControlLawBank, SelectAndNames) {
  c::LawBank<float> bank;
  EXPECT_EQ(bank.selected(), c::LawKind::smc);
  for (std::size_t i = 0; i < c::kLawKindCount; ++i) {
    bank.select(kind(i));
    EXPECT_EQ(bank.selected(), kind(i));
    for (std::size_t j = 0; j < i; ++j) EXPECT_STRNE(c::law_name(kind(i)), c::law_name(kind(j)));
  }
  // Every choice's name parses back to it; sliding mode choices name their figure.
  for (std::size_t i = 0; i < c::kLawChoiceCount; ++i) {
    const c::LawChoice choice = c::law_choice(i);
    c::LawChoice parsed{};
    ASSERT_TRUE(c::law_from_name(c::choice_name(choice), parsed)) << c::choice_name(choice);
    EXPECT_EQ(parsed.kind, choice.kind);
    if (choice.kind == c::LawKind::smc) {
      EXPECT_EQ(parsed.smc, choice.smc);
    }
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_STRNE(c::choice_name(choice), c::choice_name(c::law_choice(j)));
  }
  c::LawChoice fig13{};
  ASSERT_TRUE(c::law_from_name("smc_fig13", fig13));
  EXPECT_EQ(fig13.kind, c::LawKind::smc);
  EXPECT_EQ(fig13.smc, c::SmcConfig::fig13);
  c::LawChoice out{c::LawKind::pid, c::SmcConfig::classical};
  EXPECT_FALSE(c::law_from_name("smc_fig", out));
  EXPECT_FALSE(c::law_from_name("pidx", out));
  EXPECT_FALSE(c::law_from_name("smc", out));  // a configuration is named by its figure
  EXPECT_EQ(out.kind, c::LawKind::pid);
  bank.select(static_cast<c::LawKind>(200));  // unknown: ignored
  EXPECT_EQ(bank.selected(), kind(c::kLawKindCount - 1));
}

TEST(ControlLawBank, ParameterEditTakesEffectNextTick) {
  c::LawBank<double> bank;
  select_choice(bank, static_cast<std::size_t>(c::SmcConfig::classical));
  ControlInput<double> in;
  in.e_m = 0.01;
  const double um = c::ReachingParams<double>{}.u_max;
  EXPECT_EQ(bank.update(in), um);
  bank.params().smc.reaching.u_max = 0.4;
  EXPECT_EQ(bank.update(in), 0.4);
}

TEST(ControlLawBank, InvalidParametersAreRefusedAtTheValve) {
  c::LawBank<double> bank;
  bank.select(c::LawKind::pid);
  ControlInput<double> in;
  in.e_m = 0.01;
  EXPECT_NE(bank.update(in), 0.0);
  EXPECT_TRUE(bank.params_ok());
  bank.params().pid.shared.u_min = 0.9;
  bank.params().pid.shared.u_max = 0.1;
  EXPECT_EQ(bank.update(in), 0.0);
  EXPECT_FALSE(bank.params_ok());
  EXPECT_FALSE(c::valid(bank.params(), c::LawKind::pid));
  EXPECT_FALSE(c::valid(bank.params()));
  EXPECT_TRUE(c::valid(bank.params(), c::LawKind::pva));  // only the pid set is bad
  bank.params().pid = {};
  EXPECT_NE(bank.update(in), 0.0);
  EXPECT_TRUE(bank.params_ok());
}

TEST(ControlLawBank, DefaultsAreAllValid) {
  const c::LawParams<float> pf;
  const c::LawParams<double> pd;
  EXPECT_TRUE(c::valid(pf));
  EXPECT_TRUE(c::valid(pd));
}

TEST(ControlLawBank, SelectResetsTheLaw) {
  c::LawBank<double> bank;
  bank.select(c::LawKind::pid);
  ControlInput<double> in;
  in.e_m = 0.001;
  for (int k = 0; k < 100; ++k) bank.update(in);
  EXPECT_GT(bank.pid().integral(), 0.0);
  bank.select(c::LawKind::pid);
  EXPECT_EQ(bank.pid().integral(), 0.0);
}

TEST(ControlLawBank, NonFiniteInputGivesClosedCentre) {
  c::LawBank<float> bank;
  for (std::size_t i = 0; i < c::kLawKindCount; ++i) {
    bank.select(kind(i));
    ControlInput<float> in;
    in.e_m = 0.01f;
    in.v_m_s = std::numeric_limits<float>::infinity();
    EXPECT_EQ(bank.update(in), 0.0f) << c::law_name(kind(i));
    in.v_m_s = 0.0f;
    in.has_pressures = true;
    in.pa_pa = std::numeric_limits<float>::quiet_NaN();
    EXPECT_EQ(bank.update(in), 0.0f) << c::law_name(kind(i));
  }
}

// The state of the selected law, through the bank's diagnostics: all finite?
bool selected_state_finite(const c::LawBank<float>& bank) {
  using servopneu::test::all_finite;
  const auto f = [](float x) { return std::isfinite(x); };
  switch (bank.selected()) {
    case c::LawKind::pid:
      return f(bank.pid().integral()) && f(bank.pid().filtered_velocity_m_s());
    case c::LawKind::nonlinear_pid:
      return f(bank.nonlinear_pid().integral()) && f(bank.nonlinear_pid().filtered_velocity_m_s());
    case c::LawKind::pva:
      return true;  // no state of its own
    case c::LawKind::adaptive_str: {
      const auto& str = bank.adaptive_str();
      const auto m = str.model();
      bool ok = f(m.a) && f(m.b) && f(m.c) && f(str.integral_m_s());
      for (const auto& row : str.covariance()) ok = ok && all_finite(row);
      return ok;
    }
    case c::LawKind::fuzzy_pd:
      return f(bank.fuzzy_pd().integral());
    case c::LawKind::neural_rbf:
      return all_finite(bank.neural_rbf().weights()) && f(bank.neural_rbf().last_network_output());
    case c::LawKind::smc:
      // Sliding mode: no state beyond the pulse counter; a non-finite input is not run.
      return f(bank.sliding_mode().signals().s_m) && f(bank.sliding_mode().signals().u_ba);
    default:
      return true;
  }
}

// valve_command() turns a NaN into 0 and clamps, so a bounded output alone proves
// nothing: the selected law's state must stay finite, and it must still push towards
// the target afterwards.
TEST(ControlLawBank, EveryLawKeepsAFiniteStateAndStillWorksAfterRandomInputs) {
  for (std::size_t i = 0; i < c::kLawKindCount; ++i) {
    SCOPED_TRACE(c::law_name(kind(i)));
    c::LawBank<float> bank;
    bank.select(kind(i));
    TestRandom rnd;
    rnd.state += i;
    for (int k = 0; k < 20000; ++k) {
      const float u = bank.update(rnd.input_sometimes_non_finite<float>());
      ASSERT_TRUE(std::isfinite(u));
      ASSERT_LE(std::fabs(u), 1.0f);
      ASSERT_TRUE(selected_state_finite(bank)) << "tick " << k;
    }
    // Not stuck at the closed centre, and towards the target (but for the adaptive law,
    // whose load estimate may call for braking while the piston is held still).
    for (const float sign : {1.0f, -1.0f}) {
      SCOPED_TRACE(sign);
      const float u = servopneu::test::steady_response(bank, sign * 0.2f);
      EXPECT_GT(kind(i) == c::LawKind::adaptive_str ? std::fabs(u) : sign * u, 0.02f);
    }
  }
}

TEST(ControlLawBank, EveryLawSettlesOnTheTestPlant) {
  // Not the physics twin: a sanity check that every default law closes a stable loop on
  // a velocity-lag-plus-integrator plant and ends near a 40 mm step's target. The
  // switching laws chatter by design: they must stay near the target, reversing the valve.
  for (std::size_t i = 0; i < c::kLawChoiceCount; ++i) {
    c::LawBank<double> bank;
    select_choice(bank, i);
    const bool switching = bank.selected() == c::LawKind::smc &&
                           bank.params().smc.reaching.kind == c::ReachingKind::switching;
    TestPlant plant = TestPlant::dsnu25_like();
    plant.y_m = 0.06;
    double worst_late_error = 0.0;
    int reversals = 0;
    double u_prev = 0.0;
    for (int k = 0; k < 3000; ++k) {
      const double u = bank.update(plant.input<double>(0.1));
      plant.step(u);
      if (k >= 2500) worst_late_error = std::max(worst_late_error, std::fabs(plant.y_m - 0.1));
      if (k >= 2500 && u * u_prev < 0.0) ++reversals;
      u_prev = u;
    }
    const char* name = c::choice_name(c::law_choice(i));
    if (switching) {
      EXPECT_LT(worst_late_error, 0.01) << name;
      EXPECT_GT(reversals, 50) << name;
    } else {
      EXPECT_LT(worst_late_error, 0.001) << name;
    }
  }
}

}  // namespace
