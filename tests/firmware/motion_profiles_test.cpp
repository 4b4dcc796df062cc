// Demand generators: limits, continuity, exact end, derivatives against finite
// differences, and replanning from a moving state (CiA 402 "change set immediately").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "firmware/motion/demand_generator.hpp"

namespace mo = servopneu::fw::motion;

namespace {

constexpr mo::MotionLimits<float> kLimits{0.3f, 3.0f, 100.0f};

// Samples a profile finely and checks everything a demand must satisfy.
template <typename Profile>
void check_profile(const Profile& p, const mo::Demand<float>& from, float target,
                   const mo::MotionLimits<float>& lim, bool jerk_limited) {
  const float T = p.duration_s();
  ASSERT_TRUE(std::isfinite(T));
  ASSERT_LT(T, 60.f);
  // Starts where asked, ends exactly at the target at rest.
  const auto s0 = p.at(0.f);
  EXPECT_FLOAT_EQ(s0.y_m, from.y_m);
  EXPECT_FLOAT_EQ(s0.v_m_s, from.v_m_s);
  const auto end = p.at(T);
  EXPECT_EQ(end.y_m, target);
  EXPECT_EQ(end.v_m_s, 0.f);
  EXPECT_EQ(end.a_m_s2, 0.f);
  EXPECT_EQ(p.at(T + 1.f).y_m, target);
  const double h = 1e-4;
  const double v_lim = std::max<double>(lim.v_max_m_s, std::fabs(from.v_m_s)) * (1 + 1e-4) + 1e-6;
  const double a_lim = std::max<double>(lim.a_max_m_s2, std::fabs(from.a_m_s2)) * (1 + 1e-4) + 1e-5;
  mo::Demand<float> prev = p.at(0.f);
  // The approach to the last sample must not jump either (rounding of the segments).
  for (double t = h; t <= T + 2 * h; t += h) {
    const auto d = p.at(static_cast<float>(t));
    ASSERT_LE(std::fabs(d.v_m_s), v_lim) << "t " << t;
    ASSERT_LE(std::fabs(d.a_m_s2), a_lim) << "t " << t;
    ASSERT_LE(std::fabs(d.y_m - prev.y_m), v_lim * h + 2e-6) << "y jump at t " << t;
    ASSERT_LE(std::fabs(d.v_m_s - prev.v_m_s), a_lim * h + 2e-5) << "v jump at t " << t;
    if (jerk_limited) {
      ASSERT_LE(std::fabs(d.a_m_s2 - prev.a_m_s2), lim.j_max_m_s3 * h * 1.001 + 1e-4)
          << "a jump at t " << t;
    }
    prev = d;
  }
  // Derivatives agree with central differences of the position (and of the velocity).
  int checked = 0;
  for (double t = 2 * h; t < T - 2 * h; t += T / 97) {
    const auto m = p.at(static_cast<float>(t - h)), c = p.at(static_cast<float>(t)),
               q = p.at(static_cast<float>(t + h));
    EXPECT_NEAR((double(q.y_m) - m.y_m) / (2 * h), c.v_m_s, 0.02 * v_lim + 2e-3) << "t " << t;
    if (jerk_limited) {
      EXPECT_NEAR((double(q.v_m_s) - m.v_m_s) / (2 * h), c.a_m_s2, 0.01 * a_lim + 0.05)
          << "t " << t;
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

}  // namespace

TEST(Trapezoid, RestToRestIsTimeOptimal) {
  mo::TrapezoidProfile<float> p;
  p.plan({0.01f, 0, 0}, 0.21f, kLimits);
  check_profile(p, {0.01f, 0, 0}, 0.21f, kLimits, false);
  // Long move: h / v + v / a.
  EXPECT_NEAR(p.duration_s(), 0.2 / 0.3 + 0.3 / 3.0, 1e-5);
  // Short move (triangle): 2 sqrt(h / a).
  p.plan({0.05f, 0, 0}, 0.048f, kLimits);
  check_profile(p, {0.05f, 0, 0}, 0.048f, kLimits, false);
  EXPECT_NEAR(p.duration_s(), 2 * std::sqrt(0.002 / 3.0), 1e-5);
}

TEST(SCurve, RestToRestMatchesTheClosedForm) {
  mo::SCurveProfile<float> p;
  p.plan({0.0f, 0, 0}, 0.2f, kLimits);
  check_profile(p, {0.0f, 0, 0}, 0.2f, kLimits, true);
  // v_max and a_max reached: T = h / v + v / a + a / j.
  EXPECT_NEAR(p.duration_s(), 0.2 / 0.3 + 0.3 / 3.0 + 3.0 / 100.0, 1e-4);
  // Tiny move, neither a_max nor v_max reached: four jerk phases, T = 4 (h / (2 j))^(1/3).
  p.plan({0.1f, 0, 0}, 0.1f - 1e-5f, kLimits);
  check_profile(p, {0.1f, 0, 0}, 0.1f - 1e-5f, kLimits, true);
  EXPECT_NEAR(p.duration_s(), 4 * std::cbrt(1e-5 / 200.0), 2e-4);
}

TEST(SCurve, ZeroMoveIsAtRest) {
  mo::SCurveProfile<float> p;
  p.plan({0.1f, 0, 0}, 0.1f, kLimits);
  EXPECT_EQ(p.duration_s(), 0.f);
  EXPECT_EQ(p.at(0.5f).y_m, 0.1f);
}

TEST(Profiles, ReplanFromMovingStatesStaysContinuousAndEndsAtTarget) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> pos(0.0f, 0.2f), frac(0.0f, 1.0f);
  for (int trial = 0; trial < 200; ++trial) {
    const float a = pos(rng), b = pos(rng), c = pos(rng);
    for (mo::DemandKind kind : {mo::DemandKind::trapezoid, mo::DemandKind::scurve}) {
      SCOPED_TRACE(::testing::Message() << mo::name(kind) << " trial " << trial);
      mo::DemandGenerator<float> gen({kind, kLimits, {}});
      gen.hold(a);
      gen.move_to(b);
      const auto ticks = static_cast<int>(frac(rng) * gen.duration_s() / 0.002f);
      for (int k = 0; k < ticks; ++k) gen.update(0.002f);
      const auto before = gen.current();
      gen.move_to(c);  // change set immediately, possibly reversing
      const auto after = gen.current();
      EXPECT_FLOAT_EQ(after.y_m, before.y_m);
      EXPECT_FLOAT_EQ(after.v_m_s, before.v_m_s);
      if (kind == mo::DemandKind::scurve) {
        EXPECT_FLOAT_EQ(after.a_m_s2, before.a_m_s2);
        mo::SCurveProfile<float> p;
        p.plan(before, c, kLimits);
        check_profile(p, before, c, kLimits, true);
      } else {
        mo::TrapezoidProfile<float> p;
        p.plan(before, c, kLimits);
        check_profile(p, before, c, kLimits, false);
      }
      int guard = 0;
      while (!gen.done() && ++guard < 100000) gen.update(0.002f);
      EXPECT_TRUE(gen.done());
      EXPECT_EQ(gen.current().y_m, c);
      EXPECT_EQ(gen.current().v_m_s, 0.f);
    }
  }
}

TEST(Profiles, ReducedLimitsDuringAMoveAreHonouredOnceReached) {
  mo::SCurveProfile<float> p;
  const mo::Demand<float> cruising{0.05f, 0.3f, 0.f};
  mo::MotionLimits<float> slow = kLimits;
  slow.v_max_m_s = 0.1f;
  p.plan(cruising, 0.2f, slow);
  check_profile(p, cruising, 0.2f, slow, true);
  // After slowing down it never exceeds the new v_max again.
  bool slowed = false;
  for (float t = 0; t < p.duration_s(); t += 1e-3f) {
    const float v = p.at(t).v_m_s;
    if (v <= 0.1f * 1.0001f) slowed = true;
    if (slowed) {
      ASSERT_LE(v, 0.1f * 1.0001f) << t;
    }
  }
  EXPECT_TRUE(slowed);
}

TEST(Sine, DerivativesAreConsistent) {
  mo::SineDemand<float> s;
  s.start(0.1f, {0.01f, 2.0f});
  EXPECT_FLOAT_EQ(s.at(0).y_m, 0.1f);
  const double h = 1e-4, w = 2 * 3.14159265358979 * 2.0;
  for (double t = 0.01; t < 1.0; t += 0.0137) {
    const auto m = s.at(float(t - h)), c = s.at(float(t)), q = s.at(float(t + h));
    EXPECT_NEAR((double(q.y_m) - m.y_m) / (2 * h), c.v_m_s, 2e-3);
    EXPECT_NEAR((double(q.v_m_s) - m.v_m_s) / (2 * h), c.a_m_s2, 2e-2);
    EXPECT_NEAR(c.y_m, 0.1 + 0.01 * std::sin(w * t), 1e-6);
  }
}

TEST(DemandGenerator, StepJumpsAtOnceAndSineNeverEnds) {
  mo::DemandGenerator<float> gen({mo::DemandKind::step, kLimits, {}});
  gen.hold(0.02f);
  EXPECT_TRUE(gen.done());
  gen.move_to(0.12f);
  EXPECT_EQ(gen.current().y_m, 0.12f);
  EXPECT_EQ(gen.current().v_m_s, 0.f);
  EXPECT_TRUE(gen.done());
  gen.configure({mo::DemandKind::sine, kLimits, {0.005f, 1.0f}});
  gen.move_to(0.f);
  EXPECT_EQ(gen.kind(), mo::DemandKind::sine);
  for (int k = 0; k < 125; ++k) gen.update(0.002f);  // a quarter period
  EXPECT_NEAR(gen.current().y_m, 0.125f, 1e-6);
  EXPECT_FALSE(gen.done());
}

TEST(DemandGenerator, TimeDoesNotDriftOverLongRuns) {
  mo::DemandGenerator<float> gen({mo::DemandKind::sine, kLimits, {0.01f, 1.0f}});
  gen.hold(0.f);
  gen.move_to(0.f);
  for (int k = 0; k < 500 * 600; ++k) gen.update(0.002f);  // ten minutes of ticks
  EXPECT_FLOAT_EQ(gen.elapsed_s(), 600.f);
  EXPECT_NEAR(gen.current().y_m, 0.f, 1e-6);  // whole periods
}

TEST(DemandGenerator, FinishedMoveDoesNotReplayWhenTimeSaturates) {
  mo::DemandGenerator<float> gen({mo::DemandKind::scurve, kLimits, {}});
  gen.hold(0.f);
  gen.move_to(0.1f);
  for (int k = 0; k < 3000; ++k) gen.update(2000.f);  // far beyond 2^32 us
  EXPECT_TRUE(gen.done());
  EXPECT_EQ(gen.current().y_m, 0.1f);
}

TEST(DemandGenerator, WorksInDouble) {
  mo::DemandGenerator<double> gen;
  gen.hold(0.0);
  gen.move_to(0.15);
  int guard = 0;
  while (!gen.done() && ++guard < 10000) gen.update(0.002);
  EXPECT_EQ(gen.current().y_m, 0.15);
}
