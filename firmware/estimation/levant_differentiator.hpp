#pragma once
// Levant's robust exact differentiator of second order, non-recursive form:
//   z0' = -k0 |e|^(2/3) sign(e) + z1,  z1' = -k1 |e|^(1/3) sign(e) + z2,  z2' = -k2 sign(e)
// with e = z0 - y, k0 = lambda2 L^(1/3), k1 = lambda1 L^(2/3), k2 = lambda0 L, where L
// bounds |y'''| (the jerk of the piston). Gains (lambda0, lambda1, lambda2) =
// (1.1, 2.12, 2): Levant, "Robust exact differentiation via sliding mode technique" and
// its higher-order extension (Int. J. Control 76(9/10), 2003), the set given for n = 2 of
// the non-recursive form (Shtessel, Edwards, Fridman, Levant, "Sliding Mode Control and
// Observation", 2014, sec. 7).
// Two discretizations, both exact for a parabola sampled without noise:
// - explicit: the Taylor terms of Livne & Levant, "Proper discretization of homogeneous
//   differentiators", Automatica 50 (2014) (z0 gets dt^2/2 * z2). The sign term makes
//   z2 chatter by about lambda0 L dt every sample, whatever the input.
// - implicit: the same Taylor prediction, then the output-injection terms evaluated at
//   the new error sigma = z0_k - y_k (implicit Euler of the correction, in the spirit of
//   Acary & Brogliato's implicit sliding modes and of Carvajal-Rubio et al., "Implicit
//   and explicit discrete-time realizations of homogeneous differentiators", IJRNC 2021;
//   this particular form is ours, derived for this file). sigma solves
//     sigma + a |sigma|^(2/3) sgn + b |sigma|^(1/3) sgn + c Sgn(sigma) = w,
//     a = dt k0, b = dt^2 k1 / 2, c = dt^3 k2, w = predicted z0 - y_k,
//   where Sgn(0) is the whole interval [-1, 1]: |w| <= c gives sigma = 0 (the state lands
//   on the measurement, no chatter); otherwise |sigma|^(1/3) is the positive root of a
//   cubic with positive coefficients, found by Newton from an upper bound. The sign
//   term enters z1 with 1.5 dt^2 k2 and z0 with dt^3 k2: with these two weights the
//   iteration on the sliding set sigma = 0 is dead-beat (both eigenvalues 0, reached in
//   two steps); the weights of a plain chain integration (dt^2/2, dt^3/6) make it
//   unstable there (eigenvalues 1 and -5) and it would chatter again.
// With a quantized input of step q the accuracy is ~ L^(i/3) q^((3-i)/3) for derivative i:
// L trades noise (larger L, more chatter) against lag (smaller L, slower tracking).
#include <cmath>

#include "firmware/estimation/estimate.hpp"

namespace servopneu::fw::estimation {

enum class LevantDiscretization : unsigned char { explicit_taylor, implicit };

template <typename Real = float>
struct LevantConfig {
  LevantDiscretization discretization = LevantDiscretization::implicit;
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
    implicit_ = cfg.discretization == LevantDiscretization::implicit;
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
    if (!(dt_s > Real(0)))
      return implicit_ ? Estimate<Real>{z0_, z1_, z2_} : at_measurement(last_dt_s_);
    if (implicit_) return update_implicit(y_meas_m, dt_s);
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
  static constexpr int kNewtonSteps = 8;  // from the upper bound: quadratic, monotone

  // The implicit step keeps the state at the last measurement (no shift needed).
  Estimate<Real> update_implicit(Real y, Real t) {
    seed_pending_ = false;
    const Real h2 = Real(0.5) * t * t;
    const Real p0 = z0_ + t * z1_ + h2 * z2_, p1 = z1_ + t * z2_, p2 = z2_;
    const Real a = t * k0_, b = h2 * k1_, c = t * t * t * k2_;
    const Real w = p0 - y;
    Real r13 = 0, s = 0;  // sgn(sigma) |sigma|^(1/3) and the (set-valued) sign
    if (std::fabs(w) <= c) {
      s = c > Real(0) ? w / c : Real(0);
    } else {
      const Real rhs = std::fabs(w) - c;  // u^3 + a u^2 + b u = rhs, u = |sigma|^(1/3) > 0
      Real u = std::cbrt(rhs);
      if (b > Real(0) && rhs / b < u) u = rhs / b;
      for (int i = 0; i < kNewtonSteps; ++i) {
        const Real f = ((u + a) * u + b) * u - rhs;
        const Real df = (Real(3) * u + Real(2) * a) * u + b;
        if (!(df > Real(0))) break;
        u -= f / df;
      }
      s = w > Real(0) ? Real(1) : Real(-1);
      r13 = s * u;
    }
    const Real r23 = r13 * std::fabs(r13);
    z2_ = p2 - t * k2_ * s;
    z1_ = p1 - t * k1_ * r13 - Real(1.5) * t * t * k2_ * s;
    z0_ = p0 - t * k0_ * r23 - h2 * k1_ * r13 - c * s;
    return {z0_, z1_, z2_};
  }

  // The recursion above yields z(t_k+1) from y(t_k); the estimate returned belongs to
  // t_k, the instant of the measurement, or it would lead the other estimators by dT.
  Estimate<Real> at_measurement(Real dt_s) const {
    return {z0_ - dt_s * z1_ + Real(0.5) * dt_s * dt_s * z2_, z1_ - dt_s * z2_, z2_};
  }

  Real k0_ = 0, k1_ = 0, k2_ = 0;
  Real z0_ = 0, z1_ = 0, z2_ = 0;
  Real last_dt_s_ = 0;
  bool seed_pending_ = true;
  bool implicit_ = false;
};

}  // namespace servopneu::fw::estimation
