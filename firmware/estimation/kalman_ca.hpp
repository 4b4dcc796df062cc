#pragma once
// Three-state Kalman filter on the constant-acceleration (white jerk) model,
//   x = [y, v, a],  x_k+1 = F x_k + w,  y_meas = y + n,
// with Q the exact discretization of a white jerk of spectral density q [m^2/s^5]
// (Bar-Shalom, Li, Kirubarajan, "Estimation with Applications to Tracking and
// Navigation", Wiley 2001, sec. 6.2.3) and R the quantization noise q_step^2 / 12.
// Unlike the alpha-beta-gamma filter it follows a changing dt exactly. Covariance kept
// as a full 3x3 (fixed size) and updated in Joseph form, which stays positive in float.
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
    x_ = {x.y_m, x.v_m_s, x.a_m_s2};
    p_ = {};
    p_[0][0] = r();
    p_[1][1] = cfg_.initial_v_std_m_s * cfg_.initial_v_std_m_s;
    p_[2][2] = cfg_.initial_a_std_m_s2 * cfg_.initial_a_std_m_s2;
  }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    if (!(dt_s > Real(0))) return {x_[0], x_[1], x_[2]};
    predict(dt_s);
    correct(y_meas_m);
    return {x_[0], x_[1], x_[2]};
  }

  const Mat& covariance() const { return p_; }

 private:
  Real r() const { return cfg_.quantum_m * cfg_.quantum_m / Real(12); }

  void predict(Real dt) {
    const Real dt2 = dt * dt;
    const Mat f = {{{Real(1), dt, Real(0.5) * dt2}, {Real(0), Real(1), dt}, {0, 0, Real(1)}}};
    x_ = {x_[0] + dt * x_[1] + Real(0.5) * dt2 * x_[2], x_[1] + dt * x_[2], x_[2]};
    const Mat fp = multiply(f, p_);
    Mat fpft{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) fpft[i][j] += fp[i][k] * f[j][k];
    const Real q = cfg_.jerk_psd_m2_s5;
    const Real dt3 = dt2 * dt, dt4 = dt3 * dt, dt5 = dt4 * dt;
    const Mat qm = {{{dt5 / Real(20), dt4 / Real(8), dt3 / Real(6)},
                     {dt4 / Real(8), dt3 / Real(3), dt2 / Real(2)},
                     {dt3 / Real(6), dt2 / Real(2), dt}}};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p_[i][j] = fpft[i][j] + q * qm[i][j];
  }

  void correct(Real y_meas) {
    const Real s = p_[0][0] + r();
    const std::array<Real, 3> k = {p_[0][0] / s, p_[1][0] / s, p_[2][0] / s};
    const Real innovation = y_meas - x_[0];
    for (int i = 0; i < 3; ++i) x_[i] += k[i] * innovation;
    // Joseph form: P = (I - K H) P (I - K H)^T + K R K^T, with H = [1 0 0].
    Mat a{};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) a[i][j] = (i == j ? Real(1) : Real(0));
      a[i][0] -= k[i];
    }
    const Mat ap = multiply(a, p_);
    const Real rr = r();
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        Real sum = k[i] * rr * k[j];
        for (int m = 0; m < 3; ++m) sum += ap[i][m] * a[j][m];
        p_[i][j] = sum;
        p_[j][i] = sum;
      }
  }

  static Mat multiply(const Mat& a, const Mat& b) {
    Mat c{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 3; ++k) c[i][j] += a[i][k] * b[k][j];
    return c;
  }

  KalmanConfig<Real> cfg_{};
  std::array<Real, 3> x_{};
  Mat p_{};
};

}  // namespace servopneu::fw::estimation
