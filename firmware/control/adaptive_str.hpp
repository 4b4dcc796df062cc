#pragma once
// Adaptive control: an indirect self-tuning regulator (STR).
// Identification (recursive least squares with forgetting) of the valve-to-velocity
// model of the axis, one tick apart,
//     v(k) = a * v(k-1) + b * u(k-1) + c          theta = [a, b, c]
// (a: velocity lag pole, b: valve gain per tick, c: constant load, e.g. weight or a
// spring preload, in velocity per tick), then certainty-equivalent pole placement:
//     v_ref      = y_d' + y_d''*dt + e / T_pos + xi  (first-order position loop)
//     xi        += dt * e / (T_pos * T_i)            (optional integral action)
//     v_next     = v + (1 - exp(-dt/T_vel)) * (v_ref - v)
//     u          = (v_next - a*v - c) / b
// so that, with the true parameters, the velocity pole is exp(-dt/T_vel) and the
// position error decays with T_pos. The integral action is not needed for an exact
// model (c absorbs a constant load), but the adaptation dead zone leaves a small bias in
// c, and friction is not a constant: xi removes what the model cannot.
// Stability safeguards (docs/control.md): a dead zone in the adaptation (no update
// while the prediction error is within the velocity-estimate noise), parameter
// projection onto physical bounds (b > b_min > 0: the valve's sign is known and the
// law never divides by ~0), a bound on the covariance trace (no covariance windup
// under forgetting without excitation), reset of a covariance that lost positive
// definiteness, and the command limit. Identification uses the command actually applied.
#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct AdaptiveStrParams {
  // Prior model (dsnu25 starting point): steady speed at u = 1 and velocity lag.
  Real prior_gain_m_s = Real(0.75);
  Real prior_tau_s = Real(0.03);
  Real prior_load_u = Real(0);  // constant load in units of u (+: pushes towards +x)
  // Projection bounds, physical: the identified model stays within these.
  Real gain_min_m_s = Real(0.05);
  Real gain_max_m_s = Real(5.0);
  Real tau_min_s = Real(0.004);
  Real tau_max_s = Real(0.5);
  Real load_max_u = Real(0.5);  // |c| <= load_max_u * b: constant load in units of u
  // Closed-loop design.
  Real position_time_constant_s = Real(0.08);
  Real velocity_time_constant_s = Real(0.02);
  Real integral_time_s = Real(0.2);      // T_i; 0 = no integral action
  Real integral_limit_m_s = Real(0.02);  // |xi| bound (anti-windup)
  Real integral_band_m = Real(0.005);    // integrate only while |e| < band (separation)
  // RLS.
  Real forgetting = Real(0.995);        // lambda in (0.9, 1]
  Real initial_covariance = Real(100);  // P0 = p0 * I
  Real covariance_trace_max = Real(1e4);
  Real adaptation_dead_zone_m_s = Real(0.0005);
  // No update while the piston is (nearly) stuck: static friction and the valve overlap
  // make v = 0 for u != 0, which RLS would read as "b is small" and answer with huge gains.
  Real adaptation_min_speed_m_s = Real(0.01);  // |prediction error| below: no update
  bool adapt = true;                           // false: fixed prior (a plain pole placement)
  Real u_limit = Real(1);
};

template <typename Real>
constexpr bool valid(const AdaptiveStrParams<Real>& p) {
  const auto in = [](Real x, Real lo, Real hi) { return x >= lo && x <= hi; };
  return in(p.gain_min_m_s, Real(1e-4), Real(100)) &&
         in(p.gain_max_m_s, p.gain_min_m_s, Real(100)) &&
         in(p.prior_gain_m_s, p.gain_min_m_s, p.gain_max_m_s) &&
         in(p.tau_min_s, Real(1e-4), Real(10)) && in(p.tau_max_s, p.tau_min_s, Real(10)) &&
         in(p.prior_tau_s, p.tau_min_s, p.tau_max_s) && in(p.load_max_u, Real(0), Real(1)) &&
         in(p.prior_load_u, -p.load_max_u, p.load_max_u) &&
         in(p.position_time_constant_s, Real(1e-3), Real(10)) &&
         in(p.velocity_time_constant_s, Real(1e-3), p.position_time_constant_s) &&
         p.forgetting > Real(0.9) && p.forgetting <= Real(1) &&
         in(p.initial_covariance, Real(1e-6), Real(1e6)) &&
         in(p.covariance_trace_max, Real(3) * p.initial_covariance, Real(1e9)) &&
         in(p.adaptation_dead_zone_m_s, Real(0), Real(1)) &&
         in(p.adaptation_min_speed_m_s, Real(0), Real(10)) &&
         (p.integral_time_s == Real(0) || in(p.integral_time_s, Real(1e-3), Real(1e3))) &&
         in(p.integral_limit_m_s, Real(0), Real(10)) && in(p.integral_band_m, Real(0), Real(10)) &&
         p.u_limit > Real(0) && p.u_limit <= Real(1);
}

// The identified model in physical terms (for logging and tests).
template <typename Real = float>
struct StrModel {
  Real a = 0;  // velocity pole per tick
  Real b = 0;  // m/s per tick per unit u
  Real c = 0;  // m/s per tick
  Real gain_m_s(Real) const { return b / (Real(1) - a); }
  Real tau_s(Real dt_s) const { return -dt_s / std::log(a); }
  Real load_u() const { return c / b; }
};

template <typename Real = float>
class AdaptiveStr {
 public:
  using Params = AdaptiveStrParams<Real>;
  static constexpr std::size_t kN = 3;

  AdaptiveStr() = default;
  explicit AdaptiveStr(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  StrModel<Real> model() const { return {theta_[0], theta_[1], theta_[2]}; }
  Real covariance_trace() const { return P_[0][0] + P_[1][1] + P_[2][2]; }
  const std::array<std::array<Real, kN>, kN>& covariance() const { return P_; }
  Real integral_m_s() const { return xi_; }  // the velocity reference's integral part
  unsigned long updates() const { return updates_; }

  // Forget everything, the identified model included (back to the prior).
  void reset() {
    model_ready_ = false;
    primed_ = false;
    updates_ = 0;
  }

  // Forget the signal history only, keep what was learned (e.g. between moves).
  void restart() {
    primed_ = false;
    xi_ = 0;
  }

  Real update(const ControlInput<Real>& in) {
    if (!finite_input(in)) return Real(0);
    const Params& p = params_;
    const Real dt = in.dt_s;
    if (!model_ready_ || dt != dt_) start(dt);
    if (primed_ && p.adapt) identify(in.v_m_s);

    const Real a = theta_[0];
    const Real b = theta_[1];
    const Real c = theta_[2];
    const Real v = in.v_m_s;
    const Real v_ref =
        in.y_d_dot_m_s + in.y_d_ddot_m_s2 * dt + in.e_m / p.position_time_constant_s + xi_;
    const Real alpha = Real(1) - std::exp(-dt / p.velocity_time_constant_s);
    const Real v_next = v + alpha * (v_ref - v);
    const Real u_raw = (v_next - a * v - c) / b;
    const Real u = valve_command(u_raw, p.u_limit);
    integrate(in.e_m, dt, u != u_raw);

    v_prev_ = v;
    u_prev_ = u;
    primed_ = true;
    return u;
  }

 private:
  // Bounds of theta for this dt, from the physical bounds of the parameters.
  void bounds(Real dt, std::array<Real, kN>& lo, std::array<Real, kN>& hi) const {
    const Params& p = params_;
    lo[0] = std::exp(-dt / p.tau_min_s);
    hi[0] = std::exp(-dt / p.tau_max_s);
    lo[1] = (Real(1) - hi[0]) * p.gain_min_m_s;
    hi[1] = (Real(1) - lo[0]) * p.gain_max_m_s;
    hi[2] = p.load_max_u * hi[1];
    lo[2] = -hi[2];
  }

  // Integral separation: integrate only near the target, so that a long move does not
  // wind it up; outside the band the integral leaks away with T_i, so that a value
  // learned at one target cannot hold the piston short of the next one. Clamping
  // anti-windup: no integration while the command is limited.
  void integrate(Real e_m, Real dt, bool saturated) {
    const Params& p = params_;
    if (p.integral_time_s <= Real(0)) return;
    if (!(std::fabs(e_m) < p.integral_band_m)) {
      xi_ *= std::exp(-dt / p.integral_time_s);
      return;
    }
    if (saturated) return;
    xi_ += dt * e_m / (p.position_time_constant_s * p.integral_time_s);
    xi_ = clamp(xi_, -p.integral_limit_m_s, p.integral_limit_m_s);
  }

  void start(Real dt) {
    const Params& p = params_;
    dt_ = dt;
    const Real a0 = std::exp(-dt / p.prior_tau_s);
    const Real b0 = (Real(1) - a0) * p.prior_gain_m_s;
    theta_ = {a0, b0, b0 * p.prior_load_u};
    reset_covariance();
    model_ready_ = true;
    primed_ = false;
    xi_ = 0;
  }

  void reset_covariance() {
    for (std::size_t i = 0; i < kN; ++i)
      for (std::size_t j = 0; j < kN; ++j) P_[i][j] = i == j ? params_.initial_covariance : Real(0);
  }

  void identify(Real v) {
    const Params& p = params_;
    const std::array<Real, kN> phi{v_prev_, u_prev_, Real(1)};
    Real prediction = 0;
    for (std::size_t i = 0; i < kN; ++i) prediction += theta_[i] * phi[i];
    const Real err = v - prediction;
    if (std::fabs(err) <= p.adaptation_dead_zone_m_s) return;
    if (std::fabs(v) < p.adaptation_min_speed_m_s &&
        std::fabs(v_prev_) < p.adaptation_min_speed_m_s)
      return;

    std::array<Real, kN> Pphi{};
    for (std::size_t i = 0; i < kN; ++i)
      for (std::size_t j = 0; j < kN; ++j) Pphi[i] += P_[i][j] * phi[j];
    Real denom = p.forgetting;
    for (std::size_t i = 0; i < kN; ++i) denom += phi[i] * Pphi[i];
    if (!(denom > Real(0))) {
      reset_covariance();
      return;
    }
    std::array<Real, kN> next = theta_;
    for (std::size_t i = 0; i < kN; ++i) next[i] += Pphi[i] / denom * err;
    // P <- (P - P phi phi' P / denom) / lambda, kept symmetric.
    for (std::size_t i = 0; i < kN; ++i)
      for (std::size_t j = i; j < kN; ++j) {
        const Real pij = (P_[i][j] - Pphi[i] * Pphi[j] / denom) / p.forgetting;
        P_[i][j] = pij;
        P_[j][i] = pij;
      }
    bound_covariance();
    project(next);
    ++updates_;
  }

  void bound_covariance() {
    const Real trace = covariance_trace();
    bool healthy = finite(trace);
    for (std::size_t i = 0; i < kN; ++i) healthy = healthy && P_[i][i] > Real(0);
    if (!healthy) {
      reset_covariance();
      return;
    }
    if (trace > params_.covariance_trace_max) {
      const Real scale = params_.covariance_trace_max / trace;
      for (auto& row : P_)
        for (auto& x : row) x *= scale;
    }
  }

  void project(const std::array<Real, kN>& next) {
    std::array<Real, kN> lo{};
    std::array<Real, kN> hi{};
    bounds(dt_, lo, hi);
    for (std::size_t i = 0; i < kN; ++i) {
      if (!finite(next[i])) return;  // keep the last good estimate
    }
    for (std::size_t i = 0; i < kN; ++i) theta_[i] = clamp(next[i], lo[i], hi[i]);
  }

  Params params_{};
  std::array<Real, kN> theta_{};
  std::array<std::array<Real, kN>, kN> P_{};
  Real dt_ = 0;
  Real v_prev_ = 0;
  Real u_prev_ = 0;
  Real xi_ = 0;
  bool model_ready_ = false;
  bool primed_ = false;
  unsigned long updates_ = 0;
};

}  // namespace servopneu::fw::control
