#pragma once
// The thesis's estimator: first and second backward differences of the measured position,
//   v_k = (y_k - y_{k-1}) / dT,   a_k = (v_k - v_{k-1}) / dT.
// No filtering at all: with 0.01 mm counts and dT = 2 ms one count of change is 5 mm/s of
// velocity and 2.5 m/s^2 of acceleration, which is exactly why the thesis's acceleration
// correction needs a better estimator (docs/estimation.md measures how much better).
#include "firmware/estimation/estimate.hpp"

namespace servopneu::fw::estimation {

template <typename Real = float>
class BackwardDifference {
 public:
  void reset(Real y0_m) { seed({y0_m, Real(0), Real(0)}); }
  // Starts from a known state (a switch of method must not make v jump).
  void seed(const Estimate<Real>& x) {
    y_prev_m_ = x.y_m;
    v_prev_m_s_ = x.v_m_s;
  }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    if (!(dt_s > Real(0))) return {y_meas_m, v_prev_m_s_, Real(0)};
    const Real v = (y_meas_m - y_prev_m_) / dt_s;
    const Real a = (v - v_prev_m_s_) / dt_s;
    y_prev_m_ = y_meas_m;
    v_prev_m_s_ = v;
    return {y_meas_m, v, a};
  }

 private:
  Real y_prev_m_ = 0;
  Real v_prev_m_s_ = 0;
};

}  // namespace servopneu::fw::estimation
