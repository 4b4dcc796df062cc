#pragma once
// Nonlinear PID: every gain is scheduled on the error magnitude by one smooth weight
//   w(e) = 1 - exp(-(e/e_scale)^2)         (0 at the target, -> 1 far from it)
//   g(e) = g_near + (g_far - g_near) * w(e)
// followed by valve dead-zone compensation. The usual servopneumatic use: stiff near
// the target (to break static friction), gentle far away (no saturation, no
// overshoot), integral only near the target (ki_far = 0, "integral separation").
#include <cmath>

#include "firmware/control/control_input.hpp"
#include "firmware/control/pid_core.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct NonlinearPidParams {
  // dsnu25 starting points found on the physics twin (docs/control.md).
  PidGains<Real> near{Real(4.5), Real(1.5), Real(0.32)};  // gains at e = 0
  PidGains<Real> far{Real(3.0), Real(0), Real(0.23)};     // gains for |e| >> e_scale
  Real e_scale_m = Real(0.017);                           // where the schedule is 63 % through
  Real dead_zone = Real(0.04);       // valve overlap + breakaway, fraction of the command
  Real dead_zone_band = Real(0.01);  // |u| over which the compensation fades in
  PidShared<Real> shared{};
};

template <typename Real>
constexpr bool valid(const NonlinearPidParams<Real>& p) {
  return valid(p.near) && valid(p.far) && valid(p.shared) && p.e_scale_m > Real(0) &&
         p.e_scale_m < Real(10) && p.dead_zone >= Real(0) && p.dead_zone < Real(0.5) &&
         p.dead_zone_band >= Real(0) && p.dead_zone_band < Real(1);
}

template <typename Real>
Real schedule_weight(Real e_m, Real e_scale_m) {
  const Real r = e_m / e_scale_m;
  return Real(1) - std::exp(-r * r);
}

template <typename Real>
PidGains<Real> scheduled_gains(const NonlinearPidParams<Real>& p, Real e_m) {
  const Real w = schedule_weight(e_m, p.e_scale_m);
  const auto mix = [w](Real near, Real far) { return near + (far - near) * w; };
  return {mix(p.near.kp_per_m, p.far.kp_per_m), mix(p.near.ki_per_m_s, p.far.ki_per_m_s),
          mix(p.near.kd_s_per_m, p.far.kd_s_per_m)};
}

template <typename Real = float>
class NonlinearPid {
 public:
  using Params = NonlinearPidParams<Real>;

  NonlinearPid() = default;
  explicit NonlinearPid(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  const PidTerms<Real>& terms() const { return core_.terms(); }
  Real integral() const { return core_.integral(); }
  Real filtered_velocity_m_s() const { return core_.filtered_velocity_m_s(); }

  void reset() { core_.reset(); }
  Real update(const ControlInput<Real>& in) {
    return core_.update(params_.shared, scheduled_gains(params_, in.e_m), in, params_.dead_zone,
                        params_.dead_zone_band);
  }

 private:
  Params params_{};
  PidCore<Real> core_{};
};

}  // namespace servopneu::fw::control
