// The two integrators on reference systems with known solutions (a stiff linear relaxation,
// a harmonic oscillator), apart from the axis.
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "plant/dormand_prince.hpp"
#include "plant/etd_rk4.hpp"

namespace servopneu::plant {
namespace {

using Vec2 = std::array<double, 2>;

// s0' = -k*(s0 - c) (stiff for large k, declared so), s1' = s0 (non-stiff, integrates it).
struct Relaxation {
  static constexpr std::array<std::size_t, 1> kStiffComponents = {0};
  double k = 1e6;
  double c = 2.0;
  bool declare_stiffness = true;
  void derivative(double, const Vec2& s, Vec2& ds) const {
    ds[0] = -k * (s[0] - c);
    ds[1] = s[0];
  }
  void derivative_and_stiff_rates(double t, const Vec2& s, Vec2& ds, Vec2& rates) const {
    derivative(t, s, ds);
    rates = {declare_stiffness ? k : 0.0, 0.0};
  }
};

// s0' = s1, s1' = -w^2 s0.
struct Oscillator {
  static constexpr std::array<std::size_t, 0> kStiffComponents = {};
  double w = 2.0;
  void derivative(double, const Vec2& s, Vec2& ds) const {
    ds[0] = s[1];
    ds[1] = -w * w * s[0];
  }
  void derivative_and_stiff_rates(double t, const Vec2& s, Vec2& ds, Vec2& rates) const {
    derivative(t, s, ds);
    rates = {0.0, 0.0};
  }
};

template <class System>
Vec2 etd_integrate(const System& sys, Vec2 s, double t_end, int steps) {
  const double h = t_end / steps;
  Vec2 f, rates;
  for (int i = 0; i < steps; ++i) {
    sys.derivative_and_stiff_rates(i * h, s, f, rates);
    etd_rk4_step(sys, i * h, h, s, f, rates);
  }
  return s;
}

TEST(EtdPhi, SeriesAndClosedFormsAgreeAtTheSwitch) {
  const EtdPhi below = etd_phi(-0.19999999);
  const EtdPhi above = etd_phi(-0.20000001);
  EXPECT_NEAR(below.phi1, above.phi1, 1e-8);
  EXPECT_NEAR(below.phi2, above.phi2, 1e-8);
  EXPECT_NEAR(below.phi3, above.phi3, 1e-8);
  const EtdPhi zero = etd_phi(0.0);
  EXPECT_DOUBLE_EQ(zero.phi1, 1.0);
  EXPECT_DOUBLE_EQ(zero.phi2, 0.5);
  EXPECT_DOUBLE_EQ(zero.phi3, 1.0 / 6.0);
  const double z = -3.0;
  EXPECT_NEAR(etd_phi(z).phi3, (std::exp(z) - 1 - z - z * z / 2) / (z * z * z), 1e-14);
}

TEST(EtdRk4, StiffRelaxationIsExactAtAnyStep) {
  // k*h = 1e4: explicit Runge-Kutta would explode, the exponential part is exact.
  const Relaxation sys;
  const Vec2 s = etd_integrate(sys, Vec2{0.0, 0.0}, 0.01, 1);
  EXPECT_NEAR(s[0], 2.0, 1e-12);
  Relaxation explicit_sys;
  explicit_sys.declare_stiffness = false;
  const Vec2 bad = etd_integrate(explicit_sys, Vec2{0.0, 0.0}, 0.01, 1);
  EXPECT_GT(std::abs(bad[0] - 2.0), 1.0);  // the same step without the declared rate fails
}

TEST(EtdRk4, FourthOrderOnANonStiffOscillator) {
  const Oscillator sys;
  const double t_end = 3.0;
  const auto error = [&](int steps) {
    const Vec2 s = etd_integrate(sys, Vec2{1.0, 0.0}, t_end, steps);
    return std::abs(s[0] - std::cos(sys.w * t_end));
  };
  const double ratio = error(50) / error(100);
  EXPECT_GT(ratio, 12.0);  // 2^4 = 16 for a fourth-order method
  EXPECT_LT(ratio, 20.0);
}

TEST(DormandPrince, MeetsItsToleranceOnTheOscillator) {
  const Oscillator sys;
  Vec2 s{1.0, 0.0};
  DormandPrinceStepper<2> stepper;
  stepper.rtol = 1e-10;
  stepper.scale = {1.0, 1.0};
  stepper.max_step_s = 0.1;
  dormand_prince_integrate(sys, 0.0, 3.0, s, stepper, [](double, Vec2&) {});
  EXPECT_NEAR(s[0], std::cos(6.0), 1e-8);
  EXPECT_NEAR(s[1], -2.0 * std::sin(6.0), 2e-8);
  EXPECT_GT(stepper.accepted, 30);
}

}  // namespace
}  // namespace servopneu::plant
