#pragma once
// Levant's robust exact differentiator of second order, non-recursive form:
//   z0' = -k0 |e|^(2/3) sign(e) + z1,  z1' = -k1 |e|^(1/3) sign(e) + z2,  z2' = -k2 sign(e)
// with e = z0 - y, k0 = lambda2 L^(1/3), k1 = lambda1 L^(2/3), k2 = lambda0 L, where L
// bounds |y'''| (the jerk of the piston). Gains (lambda0, lambda1, lambda2) =
// (1.1, 2.12, 2): Levant, "Robust exact differentiation via sliding mode technique" and
// its higher-order extension (Int. J. Control 76(9/10), 2003), the set given for n = 2 of
// the non-recursive form (Shtessel, Edwards, Fridman, Levant, "Sliding Mode Control and
// Observation", 2014, sec. 7).
// Discretized with the Taylor terms of Livne & Levant, "Proper discretization of
// homogeneous differentiators", Automatica 50 (2014): the z0 update adds dt^2/2 * z2,
// which keeps the asymptotic accuracy of the continuous differentiator in discrete time.
// With a quantized input of step q the accuracy is ~ L^(i/3) q^((3-i)/3) for derivative i:
// L trades noise (larger L, more chatter) against lag (smaller L, slower tracking).
#include <cmath>

#include "firmware/estimation/estimate.hpp"

namespace servopneu::fw::estimation {

template <typename Real = float>
struct LevantConfig {
  Real lipschitz_m_s3 = Real(500);  // bound of |y'''|; docs/estimation.md measures the choice
  Real lambda0 = Real(1.1);
  Real lambda1 = Real(2.12);
  Real lambda2 = Real(2);
};

template <typename Real = float>
class LevantDifferentiator {
 public:
  LevantDifferentiator() { configure(LevantConfig<Real>{}); }

  void configure(const LevantConfig<Real>& cfg) {
    const Real l = cfg.lipschitz_m_s3 > Real(0) ? cfg.lipschitz_m_s3 : Real(1);
    const Real l13 = std::cbrt(l);
    k0_ = cfg.lambda2 * l13;
    k1_ = cfg.lambda1 * l13 * l13;
    k2_ = cfg.lambda0 * l;
  }

  void reset(Real y0_m) { seed({y0_m, Real(0), Real(0)}); }
  void seed(const Estimate<Real>& x) {
    z0_ = x.y_m;
    z1_ = x.v_m_s;
    z2_ = x.a_m_s2;
    seed_pending_ = true;
    last_dt_s_ = 0;
  }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    if (!(dt_s > Real(0))) return at_measurement(last_dt_s_);
    if (seed_pending_) {
      // A seed is an estimate at the last measurement; bring it to this one first.
      z0_ += dt_s * z1_ + Real(0.5) * dt_s * dt_s * z2_;
      z1_ += dt_s * z2_;
      seed_pending_ = false;
    }
    last_dt_s_ = dt_s;
    const Real e = z0_ - y_meas_m;
    const Real r13 = std::cbrt(e);  // sign(e) |e|^(1/3)
    const Real r23 = r13 * std::fabs(r13);
    const Real s = e > Real(0) ? Real(1) : (e < Real(0) ? Real(-1) : Real(0));
    const Real z0 = z0_ + dt_s * (-k0_ * r23 + z1_) + Real(0.5) * dt_s * dt_s * z2_;
    const Real z1 = z1_ + dt_s * (-k1_ * r13 + z2_);
    const Real z2 = z2_ - dt_s * k2_ * s;
    z0_ = z0;
    z1_ = z1;
    z2_ = z2;
    return at_measurement(dt_s);
  }

 private:
  // The recursion above yields z(t_k+1) from y(t_k); the estimate returned belongs to
  // t_k, the instant of the measurement, or it would lead the other estimators by dT.
  Estimate<Real> at_measurement(Real dt_s) const {
    return {z0_ - dt_s * z1_ + Real(0.5) * dt_s * dt_s * z2_, z1_ - dt_s * z2_, z2_};
  }

  Real k0_ = 0, k1_ = 0, k2_ = 0;
  Real z0_ = 0, z1_ = 0, z2_ = 0;
  Real last_dt_s_ = 0;
  bool seed_pending_ = true;
};

}  // namespace servopneu::fw::estimation
