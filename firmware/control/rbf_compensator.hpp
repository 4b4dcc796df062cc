#pragma once
// Neural network control: a radial-basis-function network that learns online, added
// to a PD law on the sliding variable (Lewis-style adaptive neural compensation):
//   s   = e' + lambda * e                               (m/s)
//   u   = k_s * s + kff_v * y_d' + W' * phi(x)
//   x   = (v_r, y),  v_r = y_d' + lambda * e            (reference velocity, position)
//   phi = Gaussians on a fixed grid of kRbfV x kRbfY centres over [-v_max, v_max] x
//         [y_min, y_max], widths equal to the grid spacing
//   W  += dt * eta * (phi * s - sigma * |s| * W)        (gradient of s^2/2 with
//         e-modification), only while |s| > s_dead, then each |W_i| <= w_max
// The network learns what the PD part would otherwise leave as error: friction as a
// function of the velocity, position-dependent loads (gravity on an incline, a spring),
// and the valve's nonlinear gain. Bounded learning: the dead zone stops learning from
// noise, e-modification keeps the weights from drifting, projection bounds them.
#include <array>
#include <cmath>
#include <cstddef>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

inline constexpr std::size_t kRbfV = 7;  // centres along the reference velocity
inline constexpr std::size_t kRbfY = 5;  // centres along the position
inline constexpr std::size_t kRbfN = kRbfV * kRbfY;

template <typename Real = float>
struct RbfParams {
  // dsnu25 starting points found on the physics twin (docs/control.md).
  Real lambda_per_s = Real(14);     // s = e' + lambda*e: position-error bandwidth
  Real k_s_s_per_m = Real(0.092);   // u per m/s of s  (kp = k_s*lambda = 1.3 /m)
  Real kff_v_s_per_m = Real(0.15);  // u per m/s of y_d' (1 / small-signal speed gain)
  Real v_max_m_s = Real(0.6);       // velocity span of the grid
  Real y_min_m = Real(0);           // position span of the grid (the stroke)
  Real y_max_m = Real(0.2);
  Real learning_rate = Real(0.6);              // eta, u per (m/s) per s per unit activation
  Real e_modification = Real(0.01);            // sigma (dimensionless leak of the weights)
  Real learning_dead_zone_m_s = Real(0.0005);  // |s| below: no learning
  Real weight_max = Real(0.5);                 // |W_i| bound, in u
  bool learn = true;
};

template <typename Real>
constexpr bool valid(const RbfParams<Real>& p) {
  return p.lambda_per_s > Real(0) && p.lambda_per_s < Real(1e4) && p.k_s_s_per_m >= Real(0) &&
         p.k_s_s_per_m < Real(1e3) && p.kff_v_s_per_m > Real(-1e3) && p.kff_v_s_per_m < Real(1e3) &&
         p.v_max_m_s > Real(0) && p.v_max_m_s < Real(100) && p.y_max_m > p.y_min_m &&
         p.y_max_m - p.y_min_m < Real(100) && p.learning_rate >= Real(0) &&
         p.learning_rate < Real(1e6) && p.e_modification >= Real(0) &&
         p.e_modification < Real(1e3) && p.learning_dead_zone_m_s >= Real(0) &&
         p.learning_dead_zone_m_s < Real(10) && p.weight_max >= Real(0) && p.weight_max <= Real(1);
}

template <typename Real = float>
class RbfCompensator {
 public:
  using Params = RbfParams<Real>;

  RbfCompensator() = default;
  explicit RbfCompensator(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  const std::array<Real, kRbfN>& weights() const { return w_; }
  Real last_network_output() const { return u_nn_; }

  // Forget the learned weights too (a new axis); restart() keeps them.
  void reset() {
    w_.fill(Real(0));
    u_nn_ = 0;
  }
  void restart() { u_nn_ = 0; }

  Real update(const ControlInput<Real>& in) {
    if (!finite_input(in)) return Real(0);
    const Params& p = params_;
    const Real s = in.e_dot_m_s + p.lambda_per_s * in.e_m;
    const Real v_r = in.y_d_dot_m_s + p.lambda_per_s * in.e_m;
    std::array<Real, kRbfN> phi{};
    activations(v_r, in.y_m, phi);
    u_nn_ = 0;
    for (std::size_t i = 0; i < kRbfN; ++i) u_nn_ += w_[i] * phi[i];
    const Real u = valve_command(p.k_s_s_per_m * s + p.kff_v_s_per_m * in.y_d_dot_m_s + u_nn_);
    if (p.learn && std::fabs(s) > p.learning_dead_zone_m_s) learn(phi, s, in.dt_s);
    return u;
  }

 private:
  void activations(Real v_r, Real y, std::array<Real, kRbfN>& phi) const {
    const Params& p = params_;
    const Real dv = Real(2) * p.v_max_m_s / Real(kRbfV - 1);
    const Real dy = (p.y_max_m - p.y_min_m) / Real(kRbfY - 1);
    // Inputs outside the grid are held at its edge: the network extrapolates flat.
    const Real vc = clamp(v_r, -p.v_max_m_s, p.v_max_m_s);
    const Real yc = clamp(y, p.y_min_m, p.y_max_m);
    std::array<Real, kRbfV> gv{};
    std::array<Real, kRbfY> gy{};
    for (std::size_t i = 0; i < kRbfV; ++i) {
      const Real r = (vc - (-p.v_max_m_s + dv * Real(i))) / dv;
      gv[i] = std::exp(-r * r);
    }
    for (std::size_t j = 0; j < kRbfY; ++j) {
      const Real r = (yc - (p.y_min_m + dy * Real(j))) / dy;
      gy[j] = std::exp(-r * r);
    }
    for (std::size_t i = 0; i < kRbfV; ++i)
      for (std::size_t j = 0; j < kRbfY; ++j) phi[i * kRbfY + j] = gv[i] * gy[j];
  }

  void learn(const std::array<Real, kRbfN>& phi, Real s, Real dt) {
    const Params& p = params_;
    const Real abs_s = std::fabs(s);
    for (std::size_t i = 0; i < kRbfN; ++i) {
      const Real dw = dt * p.learning_rate * (phi[i] * s - p.e_modification * abs_s * w_[i]);
      const Real next = clamp(w_[i] + dw, -p.weight_max, p.weight_max);
      if (finite(next)) w_[i] = next;
    }
  }

  Params params_{};
  std::array<Real, kRbfN> w_{};
  Real u_nn_ = 0;
};

}  // namespace servopneu::fw::control
