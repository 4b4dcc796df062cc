#pragma once
// Adaptive Dormand-Prince 5(4) (Dormand & Prince 1980; Hairer, Norsett & Wanner, Solving
// ODEs I, II.5) with first-same-as-last stages, the accurate reference integrator. Error per
// component against atol_i + rtol*|s_i|, atol_i = rtol*scale_i. No allocation.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace servopneu::plant {

template <std::size_t N>
struct DormandPrinceStepper {
  double rtol = 1e-9;
  std::array<double, N> scale{};  // typical magnitude of each component
  double max_step_s = 1e-3;
  double min_step_s = 1e-12;
  double step_s = 1e-6;  // proposal for the next step, kept between calls
  long accepted = 0;
  long rejected = 0;
};

// Integrates s from t0_s to t1_s. accept(t, s) sees every accepted state and may project it
// back onto the physical domain.
template <class System, std::size_t N, class Accept>
void dormand_prince_integrate(const System& system, double t0_s, double t1_s,
                              std::array<double, N>& s, DormandPrinceStepper<N>& stepper,
                              const Accept& accept) {
  using Vec = std::array<double, N>;
  constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  constexpr double a21 = 1.0 / 5;
  constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                   a54 = -212.0 / 729;
  constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                   a65 = -5103.0 / 18656;
  constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784,
                   b6 = 11.0 / 84;
  // b - b_hat (the embedded fourth-order weights), for the error estimate.
  constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                   e6 = 22.0 / 525, e7 = -1.0 / 40;

  Vec k1, k2, k3, k4, k5, k6, k7, y, ynew;
  double t = t0_s;
  system.derivative(t, s, k1);
  while (t < t1_s) {
    double h = std::clamp(stepper.step_s, stepper.min_step_s, stepper.max_step_s);
    const bool last = t + h >= t1_s;
    if (last) h = t1_s - t;
    for (std::size_t i = 0; i < N; ++i) y[i] = s[i] + h * a21 * k1[i];
    system.derivative(t + c2 * h, y, k2);
    for (std::size_t i = 0; i < N; ++i) y[i] = s[i] + h * (a31 * k1[i] + a32 * k2[i]);
    system.derivative(t + c3 * h, y, k3);
    for (std::size_t i = 0; i < N; ++i) {
      y[i] = s[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    }
    system.derivative(t + c4 * h, y, k4);
    for (std::size_t i = 0; i < N; ++i) {
      y[i] = s[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    }
    system.derivative(t + c5 * h, y, k5);
    for (std::size_t i = 0; i < N; ++i) {
      y[i] = s[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    }
    system.derivative(t + h, y, k6);
    for (std::size_t i = 0; i < N; ++i) {
      ynew[i] = s[i] + h * (b1 * k1[i] + b3 * k3[i] + b4 * k4[i] + b5 * k5[i] + b6 * k6[i]);
    }
    system.derivative(t + h, ynew, k7);
    double err = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double e =
          h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
      const double tol =
          stepper.rtol * (stepper.scale[i] + std::max(std::abs(s[i]), std::abs(ynew[i])));
      const double ratio = std::abs(e) / tol;
      err = std::isfinite(ratio) && std::isfinite(ynew[i]) ? std::max(err, ratio) : 1e300;
    }
    if (err <= 1.0 || h <= stepper.min_step_s) {
      t = last ? t1_s : t + h;
      s = ynew;
      accept(t, s);
      if (s == ynew) {
        k1 = k7;  // first same as last, unless accept() moved the state
      } else {
        system.derivative(t, s, k1);
      }
      ++stepper.accepted;
      const double grow = err > 0.0 ? 0.9 * std::pow(err, -0.2) : 5.0;
      // Keep the proposal of a full step when only the end of the interval shortened it.
      if (!last) stepper.step_s = h * std::clamp(grow, 0.2, 5.0);
    } else {
      ++stepper.rejected;
      stepper.step_s = h * std::clamp(0.9 * std::pow(err, -0.2), 0.1, 0.9);
    }
  }
}

}  // namespace servopneu::plant
