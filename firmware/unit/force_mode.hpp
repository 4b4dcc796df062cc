#pragma once
// Force mode (mode of operation -3, docs/plc.md "Force mode"): one press. Started by
// controlword bit 4's rising edge, the unit first approaches the target position (holding
// 2, with the Profile Position profile objects) with the position law; once there (target
// reached) the press begins: the force set value ramps at force.ramp from the force
// measured then to force.target and the force loop (firmware/control/force_control.hpp)
// drives the valve instead of the position law. Force reached: |F - target| within
// force.window for force.window_time once the ramp is done. The piston may travel
// force.stroke from where the press began; farther, the workpiece is missing: the press
// ends in stroke_exceeded (the unit faults with 0xFF20). Halt, a mode change, disable,
// quick stop and every fault interrupt a press (abort(); the position law then holds).
#include <cmath>
#include <cstdint>

#include "firmware/control/force_control.hpp"
#include "firmware/unit/force_objects.hpp"
#include "firmware/unit/supervision/dwell_timer.hpp"
#include "firmware/unit/supervision/monitors.hpp"

namespace servopneu::fw::unit {

// Input force_status (docs/plc.md "Force mode").
enum class ForceStatus : std::uint8_t {
  idle = 0,             // no press started
  approaching = 1,      // moving to the approach position (position law)
  ramping = 2,          // force loop on, the set value still ramping
  holding = 3,          // force loop on, the set value at the target
  interrupted = 4,      // halt, mode change, disable, quick stop or a fault
  stroke_exceeded = 5,  // the piston went beyond force.stroke: fault 0xFF20
  refused = 6,          // no pressure readings (0xFF21) or the force out of reach (0xFF22)
};

template <typename Real = float>
class ForceMode {
 public:
  // Bit 4's edge: the approach starts (the unit moves the demand), aiming at `target_n`.
  void start(Real target_n) {
    target_n_ = target_n;
    status_ = ForceStatus::approaching;
    reached_ = false;
    stroke_m_ = 0;
    window_timer_.reset();
  }
  void refuse() { status_ = ForceStatus::refused; }

  // The approach has arrived: the press begins here, on the force measured now.
  void begin_press(Real y_m, Real force_n) {
    start_m_ = y_m;
    reference_n_ = force_n;
    loop_.reset(force_n);
    status_ = ForceStatus::ramping;
  }

  // One tick of the press: the valve command of the force loop, on the axis model at the
  // estimated position and the measured chamber pressures (the valve's force rate per
  // command K_q, the air's stiffness K), the estimated velocity and the measured force.
  Real press(const ForceParams& p, const control::PneumaticAxisModel<Real>& model, Real dt_s,
             std::uint32_t elapsed_us, Real y_m, Real v_m_s, Real pa_pa, Real pb_pa, Real force_n,
             Real u_limit) {
    const Real step = static_cast<Real>(p.ramp_n_s) * dt_s;
    const Real before = reference_n_;
    const Real gap = target_n_ - reference_n_;
    reference_n_ = std::fabs(gap) <= step ? target_n_ : reference_n_ + (gap > 0 ? step : -step);
    if (reference_n_ == target_n_) status_ = ForceStatus::holding;
    control::ForceLoopInput<Real> in;
    in.dt_s = dt_s;
    in.reference_n = reference_n_;
    in.reference_rate_n_s = dt_s > Real(0) ? (reference_n_ - before) / dt_s : Real(0);
    in.force_n = force_n;
    in.plant = control::force_plant(model, y_m, pa_pa, pb_pa);
    in.velocity_m_s = v_m_s;
    in.valve_overlap = model.valve_overlap;
    in.u_limit = u_limit;
    const Real u = loop_.update(gains(p), in);
    const Real filtered = loop_.filtered_force_n();
    reached_ =
        window_timer_.update(status_ == ForceStatus::holding &&
                                 std::fabs(filtered - target_n_) <= static_cast<Real>(p.window_n),
                             elapsed_us, ms_to_us(static_cast<std::uint32_t>(p.window_time_ms)));
    stroke_m_ = y_m - start_m_;
    if (std::fabs(stroke_m_) * Real(1e9) > static_cast<Real>(p.stroke_nm)) {
      status_ = ForceStatus::stroke_exceeded;
      reached_ = false;
    }
    return u;
  }

  void abort() {
    if (active()) status_ = ForceStatus::interrupted;
    reached_ = false;
  }

  ForceStatus status() const { return status_; }
  bool approaching() const { return status_ == ForceStatus::approaching; }
  bool pressing() const {
    return status_ == ForceStatus::ramping || status_ == ForceStatus::holding;
  }
  bool active() const { return approaching() || pressing(); }
  // Force reached: in the window for the window time, after the ramp.
  bool reached() const { return reached_; }
  Real reference_n() const { return reference_n_; }
  Real target_n() const { return target_n_; }
  Real filtered_force_n() const { return loop_.filtered_force_n(); }
  // Travel since the press began (0 before), + towards larger positions.
  Real stroke_m() const { return stroke_m_; }

 private:
  static control::ForceLoopGains<Real> gains(const ForceParams& p) {
    control::ForceLoopGains<Real> g;
    g.bandwidth_rad_s = static_cast<Real>(p.bandwidth_rad_s);
    g.integral_time_s = static_cast<Real>(p.integral_time_ms) * Real(1e-3);
    g.filter_s = static_cast<Real>(p.filter_ms) * Real(1e-3);
    return g;
  }

  control::ForceLoop<Real> loop_{};
  DwellTimer window_timer_{};
  ForceStatus status_ = ForceStatus::idle;
  Real target_n_ = 0;
  Real reference_n_ = 0;
  Real start_m_ = 0;
  Real stroke_m_ = 0;
  bool reached_ = false;
};

}  // namespace servopneu::fw::unit
