#pragma once
// The PID machinery shared by the linear and the nonlinear PID: derivative on the
// measurement (filtered), anti-windup, output limit, demand feed-forward, optional
// dead-zone compensation. The gains come in every tick, so a law may schedule them.
// The integrator stores the integral term itself (in units of u), so changing ki on
// the fly does not bump the output.
#include <cmath>
#include <cstdint>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

enum class AntiWindup : std::uint8_t {
  clamping,          // conditional integration: stop while saturated the same way
  back_calculation,  // bleed the integrator by kt * (u_sat - u_unsat)
};

enum class DerivativeSource : std::uint8_t {
  measurement_difference,  // backward difference of y_m, then the low-pass
  estimated_velocity,      // the estimator's v_m_s, then the low-pass
};

template <typename Real = float>
struct PidGains {
  Real kp_per_m = 0;    // u per metre of error
  Real ki_per_m_s = 0;  // u per metre-second of integrated error
  Real kd_s_per_m = 0;  // u per m/s of measured velocity (acts on -v, not on e')
};

// Settings common to both PIDs (everything but the gains).
template <typename Real = float>
struct PidShared {
  Real derivative_tau_s = Real(0.004);  // low-pass of the measured velocity; 0 = none
  DerivativeSource derivative_source = DerivativeSource::measurement_difference;
  AntiWindup anti_windup = AntiWindup::back_calculation;
  Real back_calculation_gain_per_s = Real(50);  // 1/T_t; used by back_calculation
  Real integral_limit = Real(0.5);              // |integral term| bound, in u
  Real u_min = Real(-1);                        // output limits, within [-1, 1]
  Real u_max = Real(1);
  Real kff_v_s_per_m = Real(0.15);  // u per m/s of y_d' (1 / small-signal speed gain)
  Real kff_a_s2_per_m = Real(0.0);  // u per m/s^2 of y_d''
};

template <typename Real>
constexpr bool valid(const PidGains<Real>& g) {
  return g.kp_per_m >= Real(0) && g.kp_per_m < Real(1e6) && g.ki_per_m_s >= Real(0) &&
         g.ki_per_m_s < Real(1e7) && g.kd_s_per_m >= Real(0) && g.kd_s_per_m < Real(1e4);
}

template <typename Real>
constexpr bool valid(const PidShared<Real>& p) {
  return p.derivative_tau_s >= Real(0) && p.derivative_tau_s < Real(1) &&
         p.back_calculation_gain_per_s >= Real(0) && p.back_calculation_gain_per_s < Real(1e5) &&
         p.integral_limit >= Real(0) && p.integral_limit <= Real(1) && p.u_min >= Real(-1) &&
         p.u_max <= Real(1) && p.u_min < p.u_max && p.kff_v_s_per_m > Real(-1e3) &&
         p.kff_v_s_per_m < Real(1e3) && p.kff_a_s2_per_m > Real(-1e2) &&
         p.kff_a_s2_per_m < Real(1e2);
}

// The terms of the last tick, for logging and for tests.
template <typename Real = float>
struct PidTerms {
  Real p = 0;
  Real i = 0;
  Real d = 0;
  Real ff = 0;
  Real u_unsat = 0;  // after dead-zone compensation, before the limit
  Real u = 0;
  bool saturated = false;
};

template <typename Real = float>
class PidCore {
 public:
  void reset() {
    integral_ = 0;
    v_filtered_ = 0;
    y_prev_ = 0;
    primed_ = false;
    terms_ = {};
  }

  Real update(const PidShared<Real>& p, const PidGains<Real>& g, const ControlInput<Real>& in,
              Real dead_zone = Real(0), Real dead_zone_band = Real(0)) {
    if (!finite_input(in)) return Real(0);
    // The first tick has no previous sample: priming avoids a derivative kick.
    const Real v_raw = p.derivative_source == DerivativeSource::estimated_velocity
                           ? in.v_m_s
                           : (primed_ ? (in.y_m - y_prev_) / in.dt_s : Real(0));
    if (!primed_ && p.derivative_source == DerivativeSource::estimated_velocity) {
      v_filtered_ = v_raw;
    }
    v_filtered_ = lowpass_step(v_filtered_, v_raw, in.dt_s, p.derivative_tau_s);
    y_prev_ = in.y_m;
    primed_ = true;

    terms_.p = g.kp_per_m * in.e_m;
    terms_.i = integral_;
    terms_.d = -g.kd_s_per_m * v_filtered_;
    terms_.ff = p.kff_v_s_per_m * in.y_d_dot_m_s + p.kff_a_s2_per_m * in.y_d_ddot_m_s2;
    const Real u_pre = terms_.p + terms_.i + terms_.d + terms_.ff;
    terms_.u_unsat = dead_zone_compensate(u_pre, dead_zone, dead_zone_band);
    terms_.u = valve_command(clamp(terms_.u_unsat, p.u_min, p.u_max));
    terms_.saturated = terms_.u != terms_.u_unsat;

    const Real di = g.ki_per_m_s * in.e_m * in.dt_s;
    if (p.anti_windup == AntiWindup::clamping) {
      const bool pushes_high = terms_.u_unsat >= p.u_max && di > Real(0);
      const bool pushes_low = terms_.u_unsat <= p.u_min && di < Real(0);
      if (!(pushes_high || pushes_low)) integral_ += di;
    } else {
      // The correction only bleeds windup off, towards zero and never through it:
      // otherwise a saturating P term (large e, ki possibly 0) would build an integral
      // of the opposite sign that kicks back when the error shrinks.
      const Real next = integral_ + di;
      const Real bled =
          next + p.back_calculation_gain_per_s * in.dt_s * (terms_.u - terms_.u_unsat);
      integral_ = next * bled > Real(0) ? bled : Real(0);
    }
    integral_ = clamp(integral_, -p.integral_limit, p.integral_limit);
    if (!finite(integral_)) integral_ = 0;
    return terms_.u;
  }

  const PidTerms<Real>& terms() const { return terms_; }
  Real integral() const { return integral_; }
  Real filtered_velocity_m_s() const { return v_filtered_; }

 private:
  Real integral_ = 0;
  Real v_filtered_ = 0;
  Real y_prev_ = 0;
  bool primed_ = false;
  PidTerms<Real> terms_{};
};

}  // namespace servopneu::fw::control
