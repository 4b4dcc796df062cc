#pragma once
// The sliding mode family as one controller composed by configuration:
//   s    = surface(e, e')                      (one line / two lines)
//   u_b  = reaching_law(s)                     (switching / boundary layers)
//   u_p  = pulse-number modification of u_b    (only outside the boundary layer, or
//                                               |s| >= s_p in its outside_s_p variant)
//   u_ba = acceleration correction of u_p      (inside |s| < s_a, on sign(e''); at rest
//                                               it passes u_p in its release_at_rest variant)
// Every figure of the thesis and classical SMC is a SlidingModeParams value
// (smc_presets.hpp), not a separate copy of the law.
#include <cmath>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"
#include "firmware/control/smc_accel_correction.hpp"
#include "firmware/control/smc_pulse_number.hpp"
#include "firmware/control/smc_reaching.hpp"
#include "firmware/control/smc_surface.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct SlidingModeParams {
  SurfaceParams<Real> surface;
  ReachingParams<Real> reaching;
  AccelCorrectionParams<Real> accel;
  PulseNumberParams<Real> pulse;
};

template <typename Real>
constexpr bool valid(const SlidingModeParams<Real>& p) {
  return valid(p.surface) && valid(p.reaching) && valid(p.accel) && valid(p.pulse);
}

// The intermediate signals of the last tick, for logging and phase-plane plots.
template <typename Real = float>
struct SlidingModeSignals {
  Real s_m = 0;
  Real lambda_s = 0;
  Real u_b = 0;   // reaching law
  Real u_p = 0;   // after pulse-number modification
  Real u_ba = 0;  // after acceleration correction (what goes to the valve)
  bool pulse = false;
  bool in_boundary_layer = false;
};

template <typename Real = float>
class SlidingModeController {
 public:
  using Params = SlidingModeParams<Real>;

  SlidingModeController() = default;
  explicit SlidingModeController(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  const SlidingModeSignals<Real>& signals() const { return sig_; }

  void reset() {
    pnm_.reset();
    sig_ = {};
  }

  Real update(const ControlInput<Real>& in) {
    const Params& p = params_;
    sig_.lambda_s = surface_lambda_s(p.surface, in.e_m);
    sig_.s_m = surface(p.surface, in.e_m, in.e_dot_m_s);
    sig_.u_b = reaching_law(p.reaching, sig_.s_m);
    sig_.in_boundary_layer = inside_boundary_layer(p.reaching, sig_.s_m);
    sig_.u_p = pnm_.apply(p.pulse, sig_.u_b, std::fabs(in.e_m),
                          in_pulse_region(p.pulse, sig_.s_m, sig_.in_boundary_layer));
    sig_.pulse = pnm_.pulse_active();
    sig_.u_ba = accel_correct(p.accel, sig_.s_m, in.e_ddot_m_s2, sig_.u_p, in.v_m_s);
    return valve_command(sig_.u_ba, p.reaching.u_max);
  }

 private:
  Params params_{};
  PulseNumberModulator<Real> pnm_{};
  SlidingModeSignals<Real> sig_{};
};

}  // namespace servopneu::fw::control
