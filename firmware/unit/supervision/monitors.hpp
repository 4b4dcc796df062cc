#pragma once
// The fault monitors of the unit. Each answers two questions per tick: does it trip now
// (-> fault reaction), and is its cause still present (a fault reset is refused while it
// is). All times are DwellTimer rules on the measured tick period.
#include <cmath>
#include <cstdint>

#include "firmware/unit/supervision/dwell_timer.hpp"

namespace servopneu::fw::unit {

inline constexpr std::uint32_t ms_to_us(std::uint32_t ms) {
  return ms * 1000u;
}

struct MonitorResult {
  bool trip = false;
  bool cause_present = false;
  bool warning = false;  // outside tolerance but not yet for long enough
};

// Position sensor (0x7305): illegal quadrature transitions, bad SSI frames, and a reading
// that stays frozen while the valve is driven hard (broken scale, slipped coupling).
class PositionSensorMonitor {
 public:
  struct Sample {
    bool frame_ok = true;                   // SSI frame read and decoded (always true otherwise)
    std::uint32_t illegal_transitions = 0;  // running total from the decoder
    std::int32_t reading = 0;               // raw sensor reading (counts or SSI value)
  };
  struct Limits {
    std::uint32_t illegal_transitions_max = 0;
    std::uint16_t bad_frames_max = 0;
    std::uint32_t frozen_time_us = 0;  // 0 = off
  };

  // Forget history: the illegal-transition count restarts from the present total.
  void rebase(const Sample& sample) {
    illegal_base_ = sample.illegal_transitions;
    last_illegal_ = sample.illegal_transitions;
    bad_frames_ = 0;
    frozen_reference_ = sample.reading;
    frozen_.reset();
  }

  MonitorResult update(const Sample& s, bool driving_hard, std::uint32_t elapsed_us,
                       const Limits& lim) {
    MonitorResult r;
    const bool new_illegal = s.illegal_transitions != last_illegal_;
    last_illegal_ = s.illegal_transitions;
    const std::uint32_t illegal_since_base = s.illegal_transitions - illegal_base_;
    bad_frames_ = s.frame_ok ? 0
                             : static_cast<std::uint16_t>(bad_frames_ < 0xFFFF ? bad_frames_ + 1
                                                                               : bad_frames_);
    if (!driving_hard || !s.frame_ok || s.reading != frozen_reference_) {
      frozen_reference_ = s.reading;
      frozen_.reset();
    }
    const bool frozen = lim.frozen_time_us != 0 &&
                        frozen_.update(driving_hard && s.frame_ok, elapsed_us, lim.frozen_time_us);
    r.trip = illegal_since_base > lim.illegal_transitions_max || bad_frames_ > lim.bad_frames_max ||
             frozen;
    r.warning = illegal_since_base > 0 || bad_frames_ > 0;
    r.cause_present = new_illegal || !s.frame_ok;
    return r;
  }

 private:
  std::uint32_t illegal_base_ = 0;
  std::uint32_t last_illegal_ = 0;
  std::uint16_t bad_frames_ = 0;
  std::int32_t frozen_reference_ = 0;
  DwellTimer frozen_{};
};

// Position plausibility (0x7305): a reading whose change between ticks implies an
// acceleration beyond 500 m/s^2 (about 50 g). 6 bar on a 25 mm bore gives 294 N, 245 m/s^2
// on a 1.2 kg moving mass with nothing holding it back; closed-loop moves of the thesis
// axes stay far below. Noise on an incremental encoder is counted edge by edge, every edge
// legal, so the decoder cannot see it; the implied acceleration can (1 mm RMS of noise
// exceeds the bound in about 4 ticks of 10). One implausible pair of ticks is tolerated
// (an end-stop contact, a reading that jumped once); a run of them trips: each implausible
// tick adds kScoreHit, each plausible one takes one off.
template <typename Real = float>
class PositionPlausibilityMonitor {
 public:
  static constexpr Real kMaxAccelerationM_s2 = Real(500);
  static constexpr int kScoreHit = 4;
  static constexpr int kScoreTrip = 8;  // above this: three hits within a few ticks

  void reset() {
    primed_ = 0;
    score_ = 0;
  }

  // elapsed_s: the measured time since the previous tick (a late tick is judged on it).
  MonitorResult update(bool position_valid, Real position_m, Real elapsed_s, Real resolution_m) {
    MonitorResult r;
    if (!position_valid) {
      reset();
      return r;
    }
    bool implausible = false;
    if (primed_ == 2 && elapsed_s > Real(0)) {
      const Real step_m = position_m - previous_m_;
      // |v_now - v_before| against the largest change the axis can make over the two
      // intervals, plus the two counts quantization alone can add.
      const Real dv_m_s = step_m / elapsed_s - previous_step_m_ / previous_elapsed_s_;
      const Real allowed_m_s =
          kMaxAccelerationM_s2 * Real(0.5) * (elapsed_s + previous_elapsed_s_) +
          resolution_m * (Real(1) / elapsed_s + Real(1) / previous_elapsed_s_);
      implausible = std::fabs(dv_m_s) > allowed_m_s;
    }
    if (elapsed_s > Real(0)) {
      if (primed_ >= 1) {
        previous_step_m_ = position_m - previous_m_;
        previous_elapsed_s_ = elapsed_s;
        primed_ = 2;
      } else {
        primed_ = 1;
      }
    }
    previous_m_ = position_m;
    score_ = implausible ? score_ + kScoreHit : (score_ > 0 ? score_ - 1 : 0);
    if (score_ > 4 * kScoreTrip) score_ = 4 * kScoreTrip;
    r.trip = score_ > kScoreTrip;
    r.warning = implausible;
    r.cause_present = score_ > 0;
    return r;
  }

 private:
  int primed_ = 0;  // 0 nothing, 1 a position, 2 a position and the step before it
  int score_ = 0;
  Real previous_m_ = 0;
  Real previous_step_m_ = 0;
  Real previous_elapsed_s_ = 1;
};

// Following error (0x8611, statusword bit 13): |y_d - y| beyond the window for the timeout.
template <typename Real = float>
class FollowingErrorMonitor {
 public:
  void reset() { timer_.reset(); }
  MonitorResult update(bool active, Real error_m, std::uint32_t window_nm, std::uint32_t timeout_us,
                       std::uint32_t elapsed_us) {
    MonitorResult r;
    const bool outside =
        active && window_nm != 0 && std::fabs(error_m) * Real(1e9) > static_cast<Real>(window_nm);
    r.trip = timer_.update(outside, elapsed_us, timeout_us);
    r.warning = outside;
    return r;  // the controller is off after the reaction, so no cause outlives it
  }

 private:
  DwellTimer timer_{};
};

// Supply pressure (0x3120): while the unit drives the valve, the higher chamber pressure
// should approach supply; staying below the minimum means the supply is lost. With the
// valve at its closed centre the chambers are sealed and say nothing about the supply,
// so the cause cannot be observed after the reaction: a reset is accepted and the monitor
// trips again if the pressure is still low once the unit drives.
template <typename Real = float>
class SupplyPressureMonitor {
 public:
  void reset() { timer_.reset(); }
  MonitorResult update(bool driving, bool has_pressures, Real pa_pa, Real pb_pa,
                       std::uint32_t min_pa, std::uint32_t time_us, std::uint32_t elapsed_us) {
    MonitorResult r;
    const Real high = pa_pa > pb_pa ? pa_pa : pb_pa;
    const bool low = has_pressures && time_us != 0 && high < static_cast<Real>(min_pa);
    r.trip = timer_.update(driving && low, elapsed_us, time_us);
    r.warning = driving && low;
    return r;
  }

 private:
  DwellTimer timer_{};
};

// Communication watchdog (0x8130): no valid request for the set time while enabled.
class CommunicationWatchdog {
 public:
  void note_request() { request_seen_ = true; }
  void reset() {
    timer_.reset();
    request_seen_ = false;
  }
  MonitorResult update(bool enabled, std::uint32_t timeout_us, std::uint32_t elapsed_us) {
    MonitorResult r;
    const bool silent = enabled && timeout_us != 0 && !request_seen_;
    request_seen_ = false;
    r.trip = timer_.update(silent, elapsed_us, timeout_us);
    return r;
  }

 private:
  DwellTimer timer_{};
  bool request_seen_ = false;
};

}  // namespace servopneu::fw::unit
