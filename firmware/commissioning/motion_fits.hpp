#pragma once
// The fits the identification makes from a stretch of motion, in integrated form so that
// no sample is differentiated (a 10 um encoder makes a second difference useless).
// Linearized axis (pneumatic_axis_model.hpp): M y'' = F - F_c - c y' in one direction of
// motion (Coulomb friction constant), F the pressure force.
//
// Driven (valve open at a constant command u, from the moment the piston slides; the
// force rises as F = F0 + K_q u t - K y):
//   the motion alone:        y = v0 t + a0 t^2/2 + j t^3/6 - w_n^2 II(y) - (c/M) I(y)
//                            (the transient after the breakaway tells t^3 from II(y))
//   with the pressure force: y = v0 t + (1/M) II(F - F0) + b t^2/2 + d I(y)
// Coasting (valve closed, the air springs alone: F = F0 - K y):
//   the motion alone:        y = v0 t + a0 t^2/2 - w_n^2 II(y) - (c/M) I(y)
//   with the pressures:      F - F0 = -K y   (the stiffness, no dynamics involved)
//
// y is the position from the first sample, I and II the running (trapezoidal) time
// integrals. Time is scaled to 10 ms and position to 1 mm so float keeps its digits.
#include "firmware/commissioning/least_squares.hpp"

namespace servopneu::fw::commissioning {

template <typename Real = float>
class MotionIntegrals {
 public:
  static constexpr Real kTimeScaleS = Real(0.01);
  static constexpr Real kPositionScaleM = Real(1e-3);

  void reset() { samples_ = 0; }

  void add(Real x_m, Real force_n, Real dt_s) {
    if (samples_ == 0) {
      x0_m_ = x_m;
      f0_n_ = force_n;
      t = y = iy = iiy = f = i_f = ii_f = 0;
    } else {
      const Real dt = dt_s / kTimeScaleS;
      const Real y_new = (x_m - x0_m_) / kPositionScaleM;
      const Real f_new = force_n - f0_n_;
      const Real iy_new = iy + (y + y_new) / 2 * dt;
      iiy += (iy + iy_new) / 2 * dt;
      iy = iy_new;
      const Real if_new = i_f + (f + f_new) / 2 * dt;
      ii_f += (i_f + if_new) / 2 * dt;
      i_f = if_new;
      y = y_new;
      f = f_new;
      t += dt;
    }
    ++samples_;
  }

  int samples() const { return samples_; }

  // Scaled: t in 10 ms, y in mm, f in N (from the first sample).
  Real t = 0, y = 0, iy = 0, iiy = 0, f = 0, i_f = 0, ii_f = 0;

 private:
  int samples_ = 0;
  Real x0_m_ = 0, f0_n_ = 0;
};

// Valve open: the natural frequency from the motion, the moving mass with the force.
template <typename Real = float>
class DrivenFit {
 public:
  void reset() {
    in_.reset();
    ls_.reset();
    motion_.reset();
  }
  void add(Real x_m, Real force_n, bool has_force, Real dt_s) {
    in_.add(x_m, force_n, dt_s);
    const Real t = in_.t;
    const Real motion_row[5] = {t, t * t / 2, t * t * t / 6, in_.iiy, in_.iy};
    motion_.add(motion_row, in_.y);
    if (!has_force) return;
    const Real row[4] = {t, in_.ii_f, t * t / 2, in_.iy};
    ls_.add(row, in_.y);
  }
  bool natural_frequency_squared(Real& w2) const {
    using S = MotionIntegrals<Real>;
    Real p[5];
    if (!motion_.solve(p)) return false;
    w2 = -p[3] / (S::kTimeScaleS * S::kTimeScaleS);
    return w2 > 0;
  }
  // The I(y) coefficient of the motion fit, c/M + lambda (1/s): the seals' damping per
  // mass and the flow's pressure dependence, both properties of the axis that change
  // little along the stroke. A fit that missed the transient reads it far too low.
  bool damping_rate_per_s(Real& rate) const {
    using S = MotionIntegrals<Real>;
    Real p[5];
    if (!motion_.solve(p)) return false;
    rate = -p[4] / S::kTimeScaleS;
    return true;
  }
  bool mass_kg(Real& m) const {
    using S = MotionIntegrals<Real>;
    Real p[4];
    if (!ls_.solve(p) || !(p[1] > 0)) return false;
    m = S::kTimeScaleS * S::kTimeScaleS / (S::kPositionScaleM * p[1]);
    return true;
  }

 private:
  MotionIntegrals<Real> in_;
  LeastSquares<Real, 4> ls_;
  LeastSquares<Real, 5> motion_;
};

// Valve closed: the air spring's natural frequency, and its stiffness with pressures.
template <typename Real = float>
class CoastFit {
 public:
  void reset() {
    in_.reset();
    motion_.reset();
    spring_.reset();
  }
  void add(Real x_m, Real force_n, bool has_force, Real dt_s) {
    in_.add(x_m, force_n, dt_s);
    const Real row[4] = {in_.t, in_.t * in_.t / 2, in_.iiy, in_.iy};
    motion_.add(row, in_.y);
    if (has_force) {
      const Real spring_row[2] = {Real(1), in_.y};
      spring_.add(spring_row, in_.f);
    }
  }
  int samples() const { return in_.samples(); }

  bool natural_frequency_squared(Real& w2) const {
    using S = MotionIntegrals<Real>;
    Real p[4];
    if (!motion_.solve(p)) return false;
    w2 = -p[2] / (S::kTimeScaleS * S::kTimeScaleS);
    return w2 > 0;
  }
  bool stiffness_n_per_m(Real& k) const {
    Real p[2];
    if (!spring_.solve(p)) return false;
    k = -p[1] / MotionIntegrals<Real>::kPositionScaleM;
    return k > 0;
  }

 private:
  MotionIntegrals<Real> in_;
  LeastSquares<Real, 4> motion_;
  LeastSquares<Real, 2> spring_;
};

}  // namespace servopneu::fw::commissioning
