#pragma once
// Three-state Kalman filter on the constant-acceleration (white jerk) model,
//   x = [y, v, a],  x_k+1 = F x_k + w,  y_meas = y + n,
// with Q the exact discretization of a white jerk of spectral density q [m^2/s^5]
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", Wiley 2001, sec. 6.2.3) and R the quantization noise q_step^2 / 12.
// Unlike the alpha-beta-gamma filter it follows a changing dt exactly. The covariance is
// symmetric, so six numbers are kept; F P F^T and the Joseph-form update
// P = (I - K H) P (I - K H)^T + K R K^T (which stays positive in float) are written out
// for F's and H = [1 0 0]'s structure: a fifth of the work of general 3x3 products.
#include <array>

#include "firmware/estimation/estimate.hpp"

namespace servopneu::fw::estimation {

template <typename Real = float>
struct KalmanConfig {
  Real jerk_psd_m2_s5 = Real(500);  // white-jerk density; docs/estimation.md measures it
  Real quantum_m = Real(1e-5);      // sensor step; R = quantum^2 / 12
  Real initial_v_std_m_s = Real(0.05);
  Real initial_a_std_m_s2 = Real(5);
};

template <typename Real = float>
class KalmanCA {
 public:
  using Mat = std::array<std::array<Real, 3>, 3>;

  KalmanCA() { configure(KalmanConfig<Real>{}); }

  void configure(const KalmanConfig<Real>& cfg) { cfg_ = cfg; }

  void reset(Real y0_m) { seed({y0_m, Real(0), Real(0)}); }
  void seed(const Estimate<Real>& x) {
    x_ = x;
    p00_ = r();
    p11_ = cfg_.initial_v_std_m_s * cfg_.initial_v_std_m_s;
    p22_ = cfg_.initial_a_std_m_s2 * cfg_.initial_a_std_m_s2;
    p01_ = p02_ = p12_ = 0;
  }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    if (!(dt_s > Real(0))) return x_;
    predict(dt_s);
    correct(y_meas_m);
    return x_;
  }

  Mat covariance() const { return {{{p00_, p01_, p02_}, {p01_, p11_, p12_}, {p02_, p12_, p22_}}}; }

 private:
  Real r() const { return cfg_.quantum_m * cfg_.quantum_m / Real(12); }

  void predict(Real t) {
    const Real h = Real(0.5) * t * t;
    x_ = {x_.y_m + t * x_.v_m_s + h * x_.a_m_s2, x_.v_m_s + t * x_.a_m_s2, x_.a_m_s2};
    // Rows of F P, then (F P) F^T.
    const Real r00 = p00_ + t * p01_ + h * p02_;
    const Real r01 = p01_ + t * p11_ + h * p12_;
    const Real r02 = p02_ + t * p12_ + h * p22_;
    const Real r11 = p11_ + t * p12_;
    const Real r12 = p12_ + t * p22_;
    const Real q = cfg_.jerk_psd_m2_s5;
    const Real t2 = t * t, t3 = t2 * t, t4 = t3 * t, t5 = t4 * t;
    p00_ = r00 + t * r01 + h * r02 + q * t5 / Real(20);
    p01_ = r01 + t * r02 + q * t4 / Real(8);
    p02_ = r02 + q * t3 / Real(6);
    p11_ = r11 + t * r12 + q * t3 / Real(3);
    p12_ = r12 + q * t2 / Real(2);
    p22_ = p22_ + q * t;
  }

  void correct(Real y_meas) {
    const Real s = p00_ + r();
    const Real k0 = p00_ / s, k1 = p01_ / s, k2 = p02_ / s;
    const Real innovation = y_meas - x_.y_m;
    x_.y_m += k0 * innovation;
    x_.v_m_s += k1 * innovation;
    x_.a_m_s2 += k2 * innovation;
    // Joseph form with H = [1 0 0]: P_ij - K_i P_0j - P_i0 K_j + S K_i K_j.
    const Real c0 = p00_, c1 = p01_, c2 = p02_;  // column 0 of the prior
    auto joseph = [s](Real pij, Real ki, Real kj, Real ci, Real cj) {
      return pij - ki * cj - ci * kj + s * ki * kj;
    };
    p00_ = joseph(p00_, k0, k0, c0, c0);
    p01_ = joseph(p01_, k0, k1, c0, c1);
    p02_ = joseph(p02_, k0, k2, c0, c2);
    p11_ = joseph(p11_, k1, k1, c1, c1);
    p12_ = joseph(p12_, k1, k2, c1, c2);
    p22_ = joseph(p22_, k2, k2, c2, c2);
  }

  KalmanConfig<Real> cfg_{};
  Estimate<Real> x_{};
  Real p00_ = 0, p01_ = 0, p02_ = 0, p11_ = 0, p12_ = 0, p22_ = 0;
};

}  // namespace servopneu::fw::estimation
