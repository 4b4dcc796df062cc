#pragma once
// Homing (CiA 402 mode 6, docs/plc.md "Homing"): the state of one homing run and the
// fixed-stop search's verdicts. The unit owns the motion (a slow demand towards a far
// target, the law's command bounded at homing.stop_command); this tracks what it means:
// the piston stands still against the stop while the law's command is saturated at that
// bound, or the demand has run homing.stop_lag ahead of it (for homing.stop_time) ->
// attained; it went farther than homing.travel from the
// start, or the demand arrived at the far target without a stop -> error. Halt, quick
// stop, disable, a mode change and every fault interrupt a run (abort()).
#include <cmath>
#include <cstdint>

#include "firmware/unit/homing_objects.hpp"
#include "firmware/unit/supervision/dwell_timer.hpp"
#include "firmware/unit/supervision/monitors.hpp"

namespace servopneu::fw::unit {

enum class HomingStatus : std::uint8_t {
  not_started,  // statusword 13/12/10 = 0/0/1
  running,      // 0/0/0
  attained,     // 0/1/1 (0/1/0 until at rest)
  error,        // 1/0/0 moving, 1/0/1 at rest
  interrupted,  // halt or abort: 0/0/1 once at rest, as not started
};

template <typename Real = float>
class Homing {
 public:
  // Method 37: the home is here and now.
  void attain_here() {
    status_ = HomingStatus::attained;
    homed_ = true;
  }

  // A fixed-stop method from `start_m`; returns the far target the demand heads for (the
  // permitted travel's end: the stop must come before it).
  Real start_search(const HomingParams& p, Real start_m) {
    params_ = p;
    start_m_ = start_m;
    direction_ = p.method == kHomingFixedStopPositive ? Real(1) : Real(-1);
    stopped_timer_.reset();
    status_ = HomingStatus::running;
    return start_m + direction_ * travel_m();
  }

  // One tick of the search: the estimated position and speed, the demand, the law's
  // command before the homing bound, whether the demand has arrived at the far target.
  // Returns the new status (attained: the unit sets position := offset now).
  HomingStatus update_search(Real y_m, Real v_m_s, Real y_d_m, Real u_law, bool demand_arrived,
                             std::uint32_t elapsed_us) {
    if (status_ != HomingStatus::running) return status_;
    const bool saturated =
        u_law * direction_ >= static_cast<Real>(params_.stop_command) ||
        (y_d_m - y_m) * direction_ * Real(1e9) >= static_cast<Real>(params_.stop_lag_nm);
    const bool still = std::fabs(v_m_s) * Real(1e6) <= static_cast<Real>(params_.stop_speed_um_s);
    if (stopped_timer_.update(saturated && still, elapsed_us,
                              ms_to_us(static_cast<std::uint32_t>(params_.stop_time_ms)))) {
      attain_here();
    } else if (std::fabs(y_m - start_m_) > travel_m() || demand_arrived) {
      status_ = HomingStatus::error;
    }
    return status_;
  }

  // Halt, quick stop, disable, mode change, fault: a run under way ends interrupted.
  void abort() {
    if (status_ == HomingStatus::running) status_ = HomingStatus::interrupted;
  }
  // The reference is gone (a position sensor fault: counts may have been lost).
  void forget() {
    abort();
    homed_ = false;
  }

  HomingStatus status() const { return status_; }
  bool running() const { return status_ == HomingStatus::running; }
  bool homed() const { return homed_; }
  Real direction() const { return direction_; }

 private:
  Real travel_m() const { return static_cast<Real>(params_.travel_nm) * Real(1e-9); }

  HomingParams params_{};
  Real start_m_ = 0;
  Real direction_ = -1;
  DwellTimer stopped_timer_{};
  HomingStatus status_ = HomingStatus::not_started;
  bool homed_ = false;
};

}  // namespace servopneu::fw::unit
