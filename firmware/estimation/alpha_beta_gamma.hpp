#pragma once
// Alpha-beta-gamma (g-h-k) tracking filter on a constant-acceleration model: the
// steady-state form of the 3-state Kalman filter, three multiplies per state and no
// covariance. The gains come from one parameter, the fading-memory factor theta in (0, 1)
// (critically damped g-h-k filter, Brookner, "Tracking and Kalman Filtering Made Easy",
// Wiley 1998, sec. 1.3): g = 1 - theta^3, h = 1.5 (1 - theta^2)(1 - theta),
// k = 0.5 (1 - theta)^3. theta near 1 = long memory (smooth, laggy).
#include "firmware/estimation/estimate.hpp"

namespace servopneu::fw::estimation {

template <typename Real = float>
struct AlphaBetaGammaConfig {
  Real theta = Real(0.7);  // docs/estimation.md measures the choice
};

template <typename Real = float>
class AlphaBetaGamma {
 public:
  AlphaBetaGamma() { configure(AlphaBetaGammaConfig<Real>{}); }

  void configure(const AlphaBetaGammaConfig<Real>& cfg) {
    Real th = cfg.theta;
    if (!(th >= Real(0))) th = Real(0);
    if (th > Real(0.999)) th = Real(0.999);
    const Real one_minus = Real(1) - th;
    g_ = Real(1) - th * th * th;
    h_ = Real(1.5) * (Real(1) - th * th) * one_minus;
    k_ = Real(0.5) * one_minus * one_minus * one_minus;
  }

  void reset(Real y0_m) { seed({y0_m, Real(0), Real(0)}); }
  void seed(const Estimate<Real>& x) { x_ = x; }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    if (!(dt_s > Real(0))) return x_;
    const Real yp = x_.y_m + dt_s * (x_.v_m_s + Real(0.5) * dt_s * x_.a_m_s2);
    const Real vp = x_.v_m_s + dt_s * x_.a_m_s2;
    const Real r = y_meas_m - yp;
    x_.y_m = yp + g_ * r;
    x_.v_m_s = vp + h_ * r / dt_s;
    x_.a_m_s2 = x_.a_m_s2 + Real(2) * k_ * r / (dt_s * dt_s);
    return x_;
  }

 private:
  Real g_ = 0, h_ = 0, k_ = 0;
  Estimate<Real> x_{};
};

}  // namespace servopneu::fw::estimation
