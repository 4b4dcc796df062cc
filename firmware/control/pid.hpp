#pragma once
// Linear PID with derivative on the measurement, anti-windup, output limit and
// demand feed-forward (pid_core.hpp does the work).
//   u = kp*e + integral(ki*e) - kd*v_f + kff_v*y_d' + kff_a*y_d''
#include "firmware/control/control_input.hpp"
#include "firmware/control/pid_core.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct PidParams {
  // dsnu25 starting point found on the physics twin (docs/control.md): the axis moves at
  // about 6 m/s per unit command near the centre; kp = 6.5 /m, crossover ~40 rad/s.
  PidGains<Real> gains{Real(6.5), Real(1.5), Real(0.16)};
  PidShared<Real> shared{};
};

template <typename Real>
constexpr bool valid(const PidParams<Real>& p) {
  return valid(p.gains) && valid(p.shared);
}

template <typename Real = float>
class Pid {
 public:
  using Params = PidParams<Real>;

  Pid() = default;
  explicit Pid(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  const PidTerms<Real>& terms() const { return core_.terms(); }
  Real integral() const { return core_.integral(); }
  Real filtered_velocity_m_s() const { return core_.filtered_velocity_m_s(); }

  void reset() { core_.reset(); }
  Real update(const ControlInput<Real>& in) {
    return core_.update(params_.shared, params_.gains, in);
  }

 private:
  Params params_{};
  PidCore<Real> core_{};
};

}  // namespace servopneu::fw::control
