// Estimators on known signals, quantized like the thesis's sensors.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "firmware/estimation/estimator.hpp"

namespace est = servopneu::fw::estimation;

namespace {

constexpr double kDt = 0.002;

double quantize(double y_m, double q_m) {
  return q_m > 0 ? std::round(y_m / q_m) * q_m : y_m;
}

struct Errors {
  double v_rms = 0, a_rms = 0, v_mean = 0, a_mean = 0;
};

// RMS and mean errors of v and a after `warmup_s`, against the analytic derivatives.
template <typename Y, typename V, typename A>
Errors run(est::Estimator<float>& e, double q_m, Y y, V v, A a, double duration_s,
           double warmup_s) {
  e.reset(static_cast<float>(quantize(y(0.0), q_m)));
  Errors out;
  int n = 0;
  for (int k = 1; k * kDt <= duration_s; ++k) {
    const double t = k * kDt;
    const auto x = e.update(static_cast<float>(quantize(y(t), q_m)), static_cast<float>(kDt));
    if (t < warmup_s) continue;
    const double dv = x.v_m_s - v(t), da = x.a_m_s2 - a(t);
    out.v_rms += dv * dv;
    out.a_rms += da * da;
    out.v_mean += dv;
    out.a_mean += da;
    ++n;
  }
  out.v_rms = std::sqrt(out.v_rms / n);
  out.a_rms = std::sqrt(out.a_rms / n);
  out.v_mean /= n;
  out.a_mean /= n;
  return out;
}

// Levant's L must bound the signal's jerk; its discrete accuracy is ~ L dt in
// acceleration, so each test states the bound its signal needs.
est::Estimator<float> make(est::EstimatorKind kind, double quantum_m = 1e-5,
                           double levant_l_m_s3 = 500) {
  est::EstimatorConfig<float> cfg;
  cfg.kind = kind;
  cfg.kalman.quantum_m = static_cast<float>(quantum_m);
  cfg.levant.lipschitz_m_s3 = static_cast<float>(levant_l_m_s3);
  return est::Estimator<float>(cfg);
}

}  // namespace

TEST(BackwardDifference, ExactOnAParabolaAfterTwoSamples) {
  est::BackwardDifference<double> bd;
  const double a0 = 3.0, v0 = 0.05;
  auto y = [&](double t) { return 0.02 + v0 * t + 0.5 * a0 * t * t; };
  bd.reset(y(0));
  bd.update(y(kDt), kDt);
  for (int k = 2; k < 50; ++k) {
    const double t = k * kDt;
    const auto x = bd.update(y(t), kDt);
    // The backward difference of a parabola is its slope half a sample earlier.
    EXPECT_NEAR(x.v_m_s, v0 + a0 * (t - kDt / 2), 1e-9);
    EXPECT_NEAR(x.a_m_s2, a0, 1e-6);
    EXPECT_DOUBLE_EQ(x.y_m, y(t));
  }
}

TEST(BackwardDifference, OneCountIsFiveMillimetresPerSecond) {
  est::BackwardDifference<float> bd;
  bd.reset(0.f);
  const auto x = bd.update(1e-5f, 0.002f);
  EXPECT_NEAR(x.v_m_s, 5e-3, 1e-7);
  EXPECT_NEAR(x.a_m_s2, 2.5, 1e-4);
}

TEST(Estimators, RampVelocityIsUnbiasedAtBothQuanta) {
  for (double q : {1e-5, 1e-6}) {
    for (est::EstimatorKind kind : est::kEstimatorKinds) {
      auto e = make(kind, q, 50);  // a ramp has no jerk: any L, accuracy 1.1 * L * dt
      const double v0 = 0.08;
      const Errors err = run(
          e, q, [&](double t) { return 0.05 + v0 * t; }, [&](double) { return v0; },
          [](double) { return 0.0; }, 2.0, 1.0);
      SCOPED_TRACE(est::name(kind));
      EXPECT_NEAR(err.v_mean, 0.0, 2e-4) << "q " << q;
      EXPECT_NEAR(err.a_mean, 0.0, 0.06) << "q " << q;  // Levant: half its 1.1 L dt cycle
    }
  }
}

TEST(Estimators, ParabolaAccelerationConverges) {
  for (est::EstimatorKind kind : est::kEstimatorKinds) {
    auto e = make(kind, 1e-6, 50);
    const double a0 = 2.0;
    const Errors err = run(
        e, 1e-6, [&](double t) { return 0.01 + 0.5 * a0 * t * t; },
        [&](double t) { return a0 * t; }, [&](double) { return a0; }, 0.4, 0.2);
    SCOPED_TRACE(est::name(kind));
    EXPECT_NEAR(err.a_mean, 0.0, 0.2);
    // Backward differences lag half a sample in velocity: a0 * dt / 2 = 2 mm/s.
    EXPECT_LT(err.v_rms, kind == est::EstimatorKind::backward_difference ? 2.5e-3 : 1.5e-3);
  }
}

// The reason for anything beyond backward differences: on a 0.01 mm encoder the thesis's
// second difference has an acceleration noise larger than the signal; every robust
// estimator must be several times better on the same quantized sine.
TEST(Estimators, RobustEstimatorsBeatBackwardDifferencesOnQuantizedSine) {
  const double amp = 0.01, w = 2 * std::numbers::pi * 2.0;
  auto y = [&](double t) { return 0.1 + amp * std::sin(w * t); };
  auto v = [&](double t) { return amp * w * std::cos(w * t); };
  auto a = [&](double t) { return -amp * w * w * std::sin(w * t); };
  auto bd = make(est::EstimatorKind::backward_difference);
  const Errors base = run(bd, 1e-5, y, v, a, 3.0, 0.5);
  EXPECT_GT(base.a_rms, 1.5);  // signal amplitude is 1.58 m/s^2
  for (est::EstimatorKind kind : {est::EstimatorKind::levant, est::EstimatorKind::alpha_beta_gamma,
                                  est::EstimatorKind::kalman}) {
    auto e = make(kind, 1e-5, 5 * amp * w * w * w);  // five times the sine's jerk
    const Errors err = run(e, 1e-5, y, v, a, 3.0, 0.5);
    SCOPED_TRACE(est::name(kind));
    EXPECT_LT(err.a_rms, base.a_rms / 2.5);
    EXPECT_LT(err.v_rms, 5e-3);
  }
}

TEST(Estimators, FinerQuantumGivesSmallerKalmanError) {
  const double amp = 0.002, w = 2 * std::numbers::pi * 8.0;
  auto y = [&](double t) { return amp * std::sin(w * t); };
  auto v = [&](double t) { return amp * w * std::cos(w * t); };
  auto a = [&](double t) { return -amp * w * w * std::sin(w * t); };
  auto coarse = make(est::EstimatorKind::kalman, 1e-5);
  auto fine = make(est::EstimatorKind::kalman, 1e-6);
  const Errors c = run(coarse, 1e-5, y, v, a, 2.0, 0.5);
  const Errors f = run(fine, 1e-6, y, v, a, 2.0, 0.5);
  EXPECT_LT(f.v_rms, c.v_rms / 2);
}

TEST(Estimators, LevantIsExactOnAParabolaWithoutNoise) {
  est::LevantDifferentiator<double> lev;
  est::LevantConfig<double> cfg;
  cfg.lipschitz_m_s3 = 50;
  lev.configure(cfg);
  const double a0 = 1.5;
  lev.reset(0.0);
  est::Estimate<double> x{};
  for (int k = 1; k <= 2000; ++k) x = lev.update(0.5 * a0 * (k * kDt) * (k * kDt), kDt);
  const double t = 2000 * kDt;
  // Discrete accuracy is ~ L dt^(3-i): 1e-3 m/s^2 of chatter at most for L = 50.
  EXPECT_NEAR(x.a_m_s2, a0, 0.25);
  EXPECT_NEAR(x.v_m_s, a0 * t, 5e-3);
}

TEST(Estimator, SwitchingMethodKeepsTheEstimateContinuous) {
  auto e = make(est::EstimatorKind::kalman, 1e-6);
  e.reset(0.1f);
  const float v0 = 0.05f;
  est::Estimate<float> before{};
  int k = 1;
  for (; k <= 500; ++k) before = e.update(0.1f + v0 * float(k * kDt), float(kDt));
  e.select(est::EstimatorKind::levant);
  EXPECT_EQ(e.kind(), est::EstimatorKind::levant);
  const auto after = e.update(0.1f + v0 * float(k * kDt), float(kDt));
  EXPECT_NEAR(after.y_m, before.y_m + v0 * kDt, 1e-5);
  EXPECT_NEAR(after.v_m_s, v0, 5e-3);
}

TEST(Estimator, DispatchesToTheSelectedMethod) {
  for (est::EstimatorKind kind : est::kEstimatorKinds) {
    auto e = make(kind);
    est::BackwardDifference<float> bd;
    est::LevantDifferentiator<float> lev;
    est::AlphaBetaGamma<float> abg;
    est::KalmanCA<float> kal;
    e.reset(0.f);
    bd.reset(0.f);
    lev.reset(0.f);
    abg.reset(0.f);
    kal.reset(0.f);
    for (int k = 1; k < 20; ++k) {
      const float y = 1e-5f * float(k * k % 7);
      const auto got = e.update(y, 0.002f);
      est::Estimate<float> want{};
      const auto b = bd.update(y, 0.002f), l = lev.update(y, 0.002f), g = abg.update(y, 0.002f),
                 m = kal.update(y, 0.002f);
      switch (kind) {
        case est::EstimatorKind::backward_difference:
          want = b;
          break;
        case est::EstimatorKind::levant:
          want = l;
          break;
        case est::EstimatorKind::alpha_beta_gamma:
          want = g;
          break;
        case est::EstimatorKind::kalman:
          want = m;
          break;
      }
      // Near, not equal: the compiler may fold cbrt(L) (correctly rounded) for one object
      // and call cbrtf for the other; the methods differ from each other by far more.
      auto tol = [](float x) { return 1e-7f + 1e-4f * std::fabs(x); };
      ASSERT_NEAR(got.y_m, want.y_m, tol(want.y_m)) << est::name(kind);
      ASSERT_NEAR(got.v_m_s, want.v_m_s, tol(want.v_m_s)) << est::name(kind);
      ASSERT_NEAR(got.a_m_s2, want.a_m_s2, tol(want.a_m_s2)) << est::name(kind);
    }
  }
}

TEST(Estimator, NonPositiveDtLeavesStateUntouched) {
  for (est::EstimatorKind kind : est::kEstimatorKinds) {
    auto e = make(kind);
    e.reset(0.2f);
    const auto x = e.update(0.3f, 0.f);
    EXPECT_TRUE(std::isfinite(x.v_m_s) && std::isfinite(x.a_m_s2)) << est::name(kind);
    const auto y = e.update(0.2f, 0.002f);
    EXPECT_NEAR(y.y_m, 0.2f, 1e-6) << est::name(kind);
  }
}

TEST(KalmanCA, CovarianceStaysSymmetricPositive) {
  est::KalmanCA<float> kal;
  kal.reset(0.f);
  for (int k = 0; k < 5000; ++k) kal.update(1e-5f * float(k / 3), 0.002f);
  const auto p = kal.covariance();
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(p[i][i], 0.f);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(p[i][j], p[j][i]);
  }
  EXPECT_GT(p[0][0] * p[1][1] - p[0][1] * p[0][1], 0.f);
}

// The explicit discretization chatters by ~lambda0 L dt in z2 at any constant input; the
// implicit one lands on the measurement and rests.
TEST(LevantDifferentiator, ImplicitRestsAfterAStepWhereExplicitChatters) {
  for (auto disc :
       {est::LevantDiscretization::explicit_taylor, est::LevantDiscretization::implicit}) {
    est::LevantDifferentiator<float> lev;
    est::LevantConfig<float> cfg;
    cfg.discretization = disc;
    cfg.lipschitz_m_s3 = 500;
    lev.configure(cfg);
    lev.reset(0.05f);
    float a_late = 0, v_late = 0;
    for (int k = 1; k <= 1000; ++k) {
      const auto x = lev.update(0.051f, 0.002f);  // a 1 mm step, then constant
      if (k > 500) {
        a_late = std::max(a_late, std::fabs(x.a_m_s2));
        v_late = std::max(v_late, std::fabs(x.v_m_s));
      }
    }
    if (disc == est::LevantDiscretization::implicit) {
      EXPECT_LT(a_late, 1e-3f);
      EXPECT_LT(v_late, 1e-6f);
    } else {
      EXPECT_GT(a_late, 0.5f);  // ~ 1.1 * 500 * 0.002 = 1.1 m/s^2
    }
  }
}

// On the trajectory of a parabola the implicit form stays on it to rounding; the explicit
// one is knocked off by the rounding itself (|e|^(1/3) of a 1e-17 error is 2e-6) and
// then stays within its discrete accuracy: z2 moves in steps of 1.1 L dt = 0.11 m/s^2 for
// L = 50, and two of them were seen.
TEST(LevantDifferentiator, ParabolaIsFollowedWithinTheDiscreteAccuracy) {
  for (auto disc :
       {est::LevantDiscretization::explicit_taylor, est::LevantDiscretization::implicit}) {
    const bool implicit = disc == est::LevantDiscretization::implicit;
    est::LevantDifferentiator<double> lev;
    est::LevantConfig<double> cfg;
    cfg.discretization = disc;
    cfg.lipschitz_m_s3 = 50;
    lev.configure(cfg);
    const double a0 = 1.5, v0 = 0.02;
    auto y = [&](double t) { return 0.1 + v0 * t + 0.5 * a0 * t * t; };
    lev.seed({y(0), v0, a0});  // on the trajectory: nothing to converge
    for (int k = 1; k <= 500; ++k) {
      const double t = k * kDt;
      const auto x = lev.update(y(t), kDt);
      ASSERT_NEAR(x.y_m, y(t), implicit ? 1e-12 : 1e-6) << k << " implicit " << implicit;
      ASSERT_NEAR(x.v_m_s, v0 + a0 * t, implicit ? 1e-9 : 1e-3) << k << " implicit " << implicit;
      ASSERT_NEAR(x.a_m_s2, a0, implicit ? 1e-6 : 0.25) << k << " implicit " << implicit;
    }
  }
}
