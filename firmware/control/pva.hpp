#pragma once
// Position + velocity + acceleration feedback with demand feed-forward and valve
// dead-zone compensation (Ning and Bone 2005, the comparison of the thesis's review):
//   u_fb = kp*e - kv*v - ka*a
//   u_ff = kff_v*y_d' + kff_a*y_d''
//   u    = deadzone_comp(u_fb + u_ff)
// v and a come from the estimator. With kff_v = kv and kff_a = ka the law is the
// error form kp*e + kv*e' + ka*e''; the defaults add the inverse velocity gain of the
// axis to kff_v so that the demand's speed is commanded open loop.
#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct PvaParams {
  // dsnu25 starting points found on the physics twin (docs/control.md).
  Real kp_per_m = Real(5.6);           // u per metre of error
  Real kv_s_per_m = Real(0.21);        // u per m/s of velocity
  Real ka_s2_per_m = Real(0.0024);     // u per m/s^2 of acceleration
  Real kff_v_s_per_m = Real(0.36);     // kv + 1/(6 m/s): the axis's small-signal speed gain
  Real kff_a_s2_per_m = Real(0.0024);  // = ka
  Real dead_zone = Real(0.032);        // valve overlap + breakaway, fraction of the command
  Real dead_zone_band = Real(0.01);
  Real u_limit = Real(1);
};

template <typename Real>
constexpr bool valid(const PvaParams<Real>& p) {
  return p.kp_per_m >= Real(0) && p.kp_per_m < Real(1e6) && p.kv_s_per_m >= Real(0) &&
         p.kv_s_per_m < Real(1e4) && p.ka_s2_per_m >= Real(0) && p.ka_s2_per_m < Real(1e2) &&
         p.kff_v_s_per_m > Real(-1e3) && p.kff_v_s_per_m < Real(1e3) &&
         p.kff_a_s2_per_m > Real(-1e2) && p.kff_a_s2_per_m < Real(1e2) && p.dead_zone >= Real(0) &&
         p.dead_zone < Real(0.5) && p.dead_zone_band >= Real(0) && p.dead_zone_band < Real(1) &&
         p.u_limit > Real(0) && p.u_limit <= Real(1);
}

template <typename Real = float>
class Pva {
 public:
  using Params = PvaParams<Real>;

  Pva() = default;
  explicit Pva(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }

  void reset() {}  // PVA keeps no state of its own; the estimator holds v and a

  Real update(const ControlInput<Real>& in) {
    if (!finite_input(in)) return Real(0);
    const Params& p = params_;
    const Real u_fb = p.kp_per_m * in.e_m - p.kv_s_per_m * in.v_m_s - p.ka_s2_per_m * in.a_m_s2;
    const Real u_ff = p.kff_v_s_per_m * in.y_d_dot_m_s + p.kff_a_s2_per_m * in.y_d_ddot_m_s2;
    return valve_command(dead_zone_compensate(u_fb + u_ff, p.dead_zone, p.dead_zone_band),
                         p.u_limit);
  }

 private:
  Params params_{};
};

}  // namespace servopneu::fw::control
