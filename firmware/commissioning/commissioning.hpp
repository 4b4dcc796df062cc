#pragma once
// The unit's commissioning routine: a state machine stepped once per control tick on what
// the HAL delivers (position, chamber pressures when the axis has them, time) that returns
// the valve command. It runs, in this order and inside the soft limits:
//   1. movement test at the start position: positive pulses, each a little above the
//      last, until the reading moves a few counts, then a damper; the direction of the
//      motion against the command and against the chambers' pressure change tells swapped
//      tubing, a reversed sensor, swapped pressure sensors, a valve that does not respond,
//      a missing supply (each its own code, and nothing further runs);
//   2. static identification at mid-stroke: a slow ramp each way until the piston slides
//      (beyond the seals' presliding), and the ramp's peak pressure force (pressure sensors);
//   3. dynamic identification: runs at three speeds each way over the middle of the range
//      (velocity against command: gain and overlap per direction; with pressures, the force
//      over each run's speeding up and timed stretch: Coulomb and viscous friction), a full-command
//      burst at mid-stroke (maximum acceleration and deceleration), and driven responses at three
//      positions (each start approached in the response's own direction; a constant command
//      from rest: the air-spring natural frequency from the transient after the breakaway,
//      over a longer drive on a slow air spring, at half the speed without pressure
//      sensors, a position whose fit missed the transient taking the others' scaled along
//      the stroke; with pressures the stiffness and the moving mass from the pressure
//      force);
//   4. the result: the figures and the nominal model with the identified fields replaced.
// Near the soft limits the speed towards them is held low; leaving them ends the routine
// with soft_limit. abort() (halt, quick stop, any fault) ends it at once; the command is
// then the closed centre (0). No heap, no exceptions, bounded work per tick.
#include <cmath>
#include <cstdint>

#include "firmware/commissioning/commissioning_result.hpp"
#include "firmware/commissioning/motion_fits.hpp"
#include "firmware/commissioning/steady_flow.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::commissioning {

template <typename Real = float>
struct CommissioningInput {
  std::uint32_t time_us = 0;  // the HAL's clock (differences only)
  Real position_m = 0;
  bool has_pressures = false;
  Real pa_pa = 0;  // chamber A (cap side), absolute
  Real pb_pa = 0;  // chamber B (rod side), absolute
};

template <typename Real = float>
struct CommissioningConfig {
  // The axis as the data sheet gives it: geometry, supply, valve size. Its mass, overlap,
  // friction and valve conductance are what the routine replaces.
  control::PneumaticAxisModel<Real> nominal{};
  Real soft_min_m = Real(0.005);
  Real soft_max_m = Real(0.195);
  Real period_s = Real(0.002);
  Real settle_s = Real(0.3);
  // Within end_zone_m of a soft limit the speed towards it stays below end_zone_speed_m_s.
  Real end_zone_m = Real(0.02);
  Real end_zone_speed_m_s = Real(0.05);
  Real guard_deceleration_m_s2 = Real(20);  // assumed braking, well below what a valve gives
  // Movement test: pulses of test_pulse_s, each test_step above the last, with the valve
  // closed test_pause_s between them, up to test_command_max; it moved at test_detect_m
  // (a few counts). A pulse stores little force beyond the breakaway, so the piston slides
  // only a little however the axis is wired; the brake stops it at the first counts.
  Real test_command_max = Real(0.3);
  Real test_step = Real(0.015);
  Real test_pulse_s = Real(0.02);
  Real test_pause_s = Real(0.02);
  Real test_detect_m = Real(0.05e-3);
  // Once it moved, for test_brake_max_s: a damper against the test command (whatever the
  // wiring, that opposes the motion the test caused) while the reading moves on in the
  // test's direction faster than test_brake_stop_m_s: the pulse that moved it, mirrored,
  // plus up to test_brake_ratio times it more at test_brake_full_m_s. A brake much
  // stronger than that pulse would store the force for a lurch the other way; one that
  // ends at the first slow tick lets a vertical load slide on.
  Real test_brake_ratio = Real(1.0);
  Real test_brake_full_m_s = Real(0.05);
  Real test_brake_stop_m_s = Real(0.005);
  Real test_brake_max_s = Real(0.2);
  // The brake also ends once its command's time integral reaches test_brake_impulse_ratio
  // times that of the pulse that moved the piston (0: no such end). Air the brake sends
  // beyond what that pulse sent is stored force: on light vertical axes with the tubing
  // swapped it threw the piston back up on the closed valve (3.65 mm on a 0.48 kg dnc32
  // with the speed condition alone). 1.25-1.75 keep every campaign twin (seeds 1 and 2)
  // within 1.4 mm; 1 lets a 10.7 kg vertical load slide 2.5 mm, 2 throws the dnc32 2.6 mm.
  Real test_brake_impulse_ratio = Real(1.5);
  // Thrown back after the brake (the reading moves against the test's way): the brake's
  // air beyond the moving pulse's is stored force, which dropped a 6.8 kg vertical load
  // 2.7 mm below its start on the closed valve (seed 3 twin 42, reversed sensor). A damper
  // with the test command's sign then returns up to test_return_ratio times that excess
  // (0: none), so that the net air sent comes back towards zero.
  Real test_return_ratio = Real(1.0);
  Real pressure_change_pa = Real(0.15e5);  // a chamber "responds" beyond this
  // Static ramp at mid-stroke. The seal breaks away once the piston has slid
  // static_detect_m: beyond the seals' presliding travel (their bristles take up to about
  // 2 F_s / sigma_0 before they slide, 0.1 mm on the twin's 1e6 N/m at 50 N), which a
  // detection at a few counts measured instead of the breakaway: the force the ramp had
  // built there was the rest state's, 70-80 % below the static friction on the
  // high-friction axes (docs/commissioning.md, 2026-12-24 "static identification").
  Real static_ramp_per_s = Real(0.01);
  Real static_detect_m = Real(0.2e-3);
  // Without pressure sensors the ramp stops at the first counts, as it did before: its
  // force figure comes from the commands and is rough either way, and the longer slide
  // changed the rest states the later tests start from (two seed 1 twins' natural
  // frequencies moved from 9 to 11 %).
  Real static_detect_without_pressures_m = Real(0.05e-3);
  // The speed guesses before the velocity line (positioning, the runs' commands) start
  // from the command where the ramp first moved the reading this far: the runs' commands,
  // and with them the line's overlap and gain, as they were before the detection moved
  // beyond the presliding travel.
  Real static_first_counts_m = Real(0.05e-3);
  // Speeds of the three velocity levels (the commands come from the model's K_v).
  Real velocity_levels_m_s[3] = {Real(0.06), Real(0.12), Real(0.2)};
  Real brake_command = Real(0.6);
  // Positioning between tests.
  Real positioning_speed_m_s = Real(0.04);
  Real positioning_window_m = Real(1e-3);
  Real positioning_boost_per_s = Real(0.05);
  // Full-command burst at mid-stroke, and the pulse of the free responses.
  Real burst_command = Real(1.0);
  Real burst_s = Real(0.01);
  Real burst_max_travel_m = Real(0.015);
  Real burst_min_travel_m = Real(0.002);
  Real burst_max_s = Real(0.1);
  Real burst_damp_speed_m_s = Real(0.02);
  // The driven responses: a steady speed, fitted over fit_travel_m or fit_time_s.
  Real fit_speed_m_s = Real(0.12);
  // Without pressure sensors the frequency is the driven transient's alone, and the flow's
  // pressure dependence (lambda, about proportional to the valve's opening) adds
  // lambda c/M to the air spring's K/M: the slower drive opens the valve about half as
  // far and leaves the chambers nearer their rest state (the high-friction dgpl25 twins
  // read +10 to +25 % at 0.12 m/s, within 8 % at 0.06 m/s).
  Real fit_speed_without_pressures_m_s = Real(0.06);
  Real fit_travel_m = Real(0.015);
  Real fit_time_s = Real(0.12);
  Real fit_detect_m = Real(0.3e-3);
  Real fit_start_fraction = Real(0.5);
  // A slow air spring (a heavy axis) rings through less than fit_min_phase_rad of its
  // oscillation in fit_time_s: the transient's curvature is then hardly seen and the fit
  // scatters by 10-25 %. Where the fit over fit_time_s gives w_n fit_time_s below it, the
  // drive goes on up to fit_long_travel_m or fit_long_time_s and the longer fit is used
  // (0: never). A long drive on a light axis reads its flows' slow settling as the air
  // spring: only the slow ones get it.
  Real fit_min_phase_rad = Real(3.6);
  Real fit_long_travel_m = Real(0.03);
  Real fit_long_time_s = Real(0.25);
  // Without pressure sensors: a position whose driven fit's damping rate (c/M + lambda,
  // the same axis everywhere) is below fit_damping_ratio_min times the median of the
  // three missed the transient (a light axis whose seals damp it within a few ticks);
  // its frequency is then the others' scaled by the data sheet's air spring along the
  // stroke (0: never). On the campaign's light twins the missed fit reads 0.2-0.8 times
  // the median, the others 0.9-1.1 (0.65 left seed 1's twin 5 at 0.79 unreplaced).
  Real fit_damping_ratio_min = Real(0.85);
  // The valve conductance of the model from the steady motion of both directions
  // (steady_flow.hpp), instead of the one that gives the mid-pressure linearization the
  // measured K_v (about a third below the valve's own); and without pressure sensors the
  // mass from the rest air spring of that steady motion instead of the mid-pressure one
  // (30-40 % low). false: the earlier figures (for comparison).
  bool steady_flow_conductance = true;
  bool rest_air_spring_mass = true;
  // Without pressure sensors the static ramps' force from the force rate of the steady
  // motion's conductance (false: the steady speed per command times the mid-pressure
  // stiffness, about 37 % low).
  bool breakaway_force_rate_from_conductance = true;
  // Each response's start is approached from this far short of it (its own direction).
  Real response_approach_m = Real(0.005);
  Real spool_close_s = Real(0.006);
  Real timeout_s = Real(10);  // any single phase
};

template <typename Real>
constexpr bool valid(const CommissioningConfig<Real>& c) {
  const Real range = c.soft_max_m - c.soft_min_m;
  return control::valid(c.nominal) && range > Real(0.04) && c.period_s > Real(0) &&
         c.period_s < Real(0.1) && c.end_zone_m > Real(0) && c.end_zone_m < range / 4 &&
         c.guard_deceleration_m_s2 > Real(0) && c.test_command_max > Real(0) &&
         c.test_command_max <= Real(1) && c.test_step > Real(0) && c.test_pulse_s > Real(0) &&
         c.test_pause_s >= Real(0) && c.test_detect_m > Real(0) && c.test_brake_ratio >= Real(0) &&
         c.test_brake_ratio <= Real(4) && c.test_brake_full_m_s > Real(0) &&
         c.test_brake_stop_m_s >= Real(0) && c.test_brake_max_s >= Real(0) &&
         c.test_brake_impulse_ratio >= Real(0) && c.test_return_ratio >= Real(0) &&
         c.test_return_ratio <= Real(2) && c.static_ramp_per_s > Real(0) &&
         c.static_first_counts_m > Real(0) && c.static_detect_m >= c.static_first_counts_m &&
         c.static_detect_without_pressures_m >= c.static_first_counts_m &&
         c.velocity_levels_m_s[0] > Real(0) &&
         c.velocity_levels_m_s[1] > c.velocity_levels_m_s[0] &&
         c.velocity_levels_m_s[2] > c.velocity_levels_m_s[1] && c.brake_command > Real(0) &&
         c.brake_command <= Real(1) && c.burst_command > Real(0) && c.burst_command <= Real(1) &&
         c.burst_s > Real(0) && c.burst_max_s >= c.burst_s && c.burst_min_travel_m >= Real(0) &&
         c.positioning_speed_m_s > Real(0) && c.positioning_boost_per_s >= Real(0) &&
         c.fit_speed_m_s > Real(0) && c.fit_speed_without_pressures_m_s > Real(0) &&
         c.fit_travel_m > Real(0) && c.fit_time_s > Real(0) && c.fit_min_phase_rad >= Real(0) &&
         c.fit_long_travel_m >= c.fit_travel_m && c.fit_long_time_s >= c.fit_time_s &&
         c.fit_damping_ratio_min >= Real(0) && c.fit_damping_ratio_min < Real(1) &&
         c.response_approach_m >= Real(0) && c.timeout_s > Real(0);
}

template <typename Real = float>
class Commissioning {
 public:
  using Figures = IdentifiedFigures<Real>;
  static constexpr int kLevels = Figures::kLevels;
  static constexpr int kPoints = Figures::kFrequencyPoints;

  // The phases, in order; each one's tick is bounded.
  enum class Phase : std::uint8_t {
    idle,
    settle_start,
    movement_test,
    movement_settle,
    static_ramp,
    velocity_run,
    burst,
    response,
    finished,
  };

  // Starts (or restarts) the routine; a refused configuration ends it at once.
  void start(const CommissioningConfig<Real>& cfg) {
    // Every figure and every intermediate of a previous run goes: a second run must not
    // build on the first one's stretches, lines or positioning state.
    *this = Commissioning{};
    cfg_ = cfg;
    result_ = CommissioningResult<Real>{};
    result_.model = cfg.nominal;
    if (!valid(cfg)) return fail(CommissioningError::invalid_config);
    result_.status = CommissioningStatus::running;
    history_count_ = 0;
    first_tick_ = true;
    time_s_ = 0;
    enter(Phase::settle_start);
  }

  // Halt, quick stop, a fault: ends the routine; the next command is the closed centre.
  void abort() {
    if (result_.status == CommissioningStatus::running) fail(CommissioningError::aborted);
  }

  static constexpr Real safe_command() { return Real(0); }

  const CommissioningResult<Real>& result() const { return result_; }
  CommissioningStatus status() const { return result_.status; }
  Phase phase() const { return phase_; }
  // The response at test position `response_point()` is driving the valve from rest (its
  // first tick is the rest state the natural frequency is measured from): for a display,
  // and for the host's truth of that frequency (sim/identify_run.cpp).
  bool response_driving() const { return phase_ == Phase::response && (sub_ == 2 || sub_ == 3); }
  int response_point() const { return point_; }
  // Progress 0..100 % for a display: the phase's share of the routine.
  int progress_percent() const { return static_cast<int>(phase_) * 100 / 8; }

  // One tick: the reading in, the valve command out (u in [-1, 1]).
  Real step(const CommissioningInput<Real>& in) {
    if (result_.status != CommissioningStatus::running) return safe_command();
    observe(in);
    if (x_ < cfg_.soft_min_m || x_ > cfg_.soft_max_m) {
      fail(CommissioningError::soft_limit);
      return safe_command();
    }
    if (phase_time_s_ > cfg_.timeout_s) {
      fail(CommissioningError::identification_failed);
      return safe_command();
    }
    Real u = 0;
    switch (phase_) {
      case Phase::settle_start:
        u = settle_start();
        break;
      case Phase::movement_test:
        u = movement_test();
        break;
      case Phase::movement_settle:
        u = movement_settle();
        break;
      case Phase::static_ramp:
        u = static_ramp();
        break;
      case Phase::velocity_run:
        u = velocity_run();
        break;
      case Phase::burst:
        u = burst();
        break;
      case Phase::response:
        u = response();
        break;
      case Phase::idle:
      case Phase::finished:
        break;
    }
    if (result_.status != CommissioningStatus::running) return safe_command();
    return guard_ends(u);
  }

 private:
  static constexpr int kHistory = 8;

  // ---- reading and estimates -------------------------------------------------------
  void observe(const CommissioningInput<Real>& in) {
    Real dt = cfg_.period_s;
    if (!first_tick_) {
      const std::uint32_t dus = in.time_us - last_us_;  // wraps correctly
      const Real measured = static_cast<Real>(dus) * Real(1e-6);
      if (measured > Real(0) && measured < cfg_.period_s * 10) dt = measured;
    }
    first_tick_ = false;
    last_us_ = in.time_us;
    dt_ = dt;
    time_s_ += dt;
    phase_time_s_ += dt;
    x_ = in.position_m;
    has_p_ = in.has_pressures;
    pa_ = in.pa_pa;
    pb_ = in.pb_pa;
    force_ = has_p_ ? pressure_force_n(pa_, pb_) : Real(0);
    for (int i = kHistory - 1; i > 0; --i) history_[i] = history_[i - 1];
    history_[0] = x_;
    if (history_count_ < kHistory) ++history_count_;
    // Velocity over 2 ticks, acceleration over 3-tick spaced differences (6 ms).
    v_ = history_count_ > 2 ? (history_[0] - history_[2]) / (2 * dt) : Real(0);
    a_ = history_count_ > 6 ? (history_[0] - 2 * history_[3] + history_[6]) / (Real(9) * dt * dt)
                            : Real(0);
  }

  Real pressure_force_n(Real pa, Real pb) const {
    return control::pressure_force_n(cfg_.nominal, pa, pb);
  }

  Real range_m() const { return cfg_.soft_max_m - cfg_.soft_min_m; }
  Real at_fraction(Real f) const { return cfg_.soft_min_m + f * range_m(); }

  // The command for a steady speed (m/s, signed): the identified line once there is one,
  // else the model's K_v beyond the breakaway command of the movement test.
  Real command_for_speed(Real v) const {
    const Real dir = v >= 0 ? Real(1) : Real(-1);
    const Real speed = std::fabs(v);
    if (have_velocity_line_) {
      const Real gain = dir > 0 ? slope_pos_ : slope_neg_;
      const Real zero = dir > 0 ? zero_pos_ : zero_neg_;
      return clamp1(zero + dir * speed / gain);
    }
    const Real ov = cfg_.nominal.valve_overlap;
    const Real kv =
        control::operating_point(cfg_.nominal, at_fraction(Real(0.5))).velocity_gain_m_s;
    const Real base = dir > 0 ? (first_move_pos_ > 0 ? first_move_pos_ : ov)
                              : (first_move_neg_ > 0 ? first_move_neg_ : ov);
    return clamp1(dir * (base + speed / kv * (1 - ov)));
  }

  static Real clamp1(Real u) { return u > 1 ? Real(1) : (u < -1 ? Real(-1) : u); }

  // Speed towards a soft limit is held low near it: above end_zone_speed_m_s, once the
  // way the piston needs to stop (at guard_deceleration_m_s2) reaches into the end zone,
  // no command drives it on: a brake the phase gives stays, anything else closes the
  // valve (the air springs stop it; a reversing brake on a 2-tick speed estimate could
  // chatter on a valve stronger than the data sheet says).
  Real guard_ends(Real u) const {
    if (std::fabs(v_) <= cfg_.end_zone_speed_m_s) return u;
    const Real stop_m = v_ * v_ / (2 * cfg_.guard_deceleration_m_s2);
    const bool towards_max = v_ > 0 && x_ + stop_m > cfg_.soft_max_m - cfg_.end_zone_m;
    const bool towards_min = v_ < 0 && x_ - stop_m < cfg_.soft_min_m + cfg_.end_zone_m;
    if ((towards_max && u > 0) || (towards_min && u < 0)) return 0;
    return u;
  }

  void enter(Phase p) {
    phase_ = p;
    phase_time_s_ = 0;
    sub_ = 0;
    sub_time_s_ = 0;
  }

  void fail(CommissioningError e) {
    result_.status = CommissioningStatus::error;
    result_.error = e;
    phase_ = Phase::finished;
  }

  // Sub-steps inside a phase share this: positioning to a target, then settling.
  // Returns true once the piston has rested settle_s within the window of `target_m`.
  bool position_to(Real target_m, Real& u) {
    // Each time it overshot or drifted out, the window widens by its own width (up to 8
    // times): an axis whose seals stick far above their sliding friction lurches past a
    // 1 mm window every time; the tests need a position near the target, not on it.
    const Real window = cfg_.positioning_window_m * static_cast<Real>(1 + retries_);
    const Real e = target_m - x_;
    const int side = e > 0 ? 1 : -1;
    if (approach_side_ != 0 && side != approach_side_ && retries_ < 7) ++retries_;  // crossed it
    approach_side_ = side;
    if (std::fabs(e) > window && !positioned_) {
      rest_s_ = 0;
      const Real speed = std::fabs(e) < 10 * cfg_.positioning_window_m
                             ? cfg_.positioning_speed_m_s / 2
                             : cfg_.positioning_speed_m_s;
      // A command the valve does not answer (a breakaway or gain figure taken while the
      // axis still drifted, after a restart) would hold it short of the target for the
      // whole phase: while it does not move towards the target at half the speed, the
      // command grows at positioning_boost_per_s.
      const Real towards = e > 0 ? v_ : -v_;
      if (towards < speed / 2)
        boost_ = std::fmin(boost_ + cfg_.positioning_boost_per_s * dt_, cfg_.test_command_max);
      u = clamp1(command_for_speed(e > 0 ? speed : -speed) + (e > 0 ? boost_ : -boost_));
      // Close as soon as the remaining way is what the air spring will still carry it.
      if (e * v_ > 0 && std::fabs(e) < std::fabs(v_) * Real(0.01)) u = 0;
      return false;
    }
    positioned_ = true;
    boost_ = 0;
    u = 0;
    rest_s_ += dt_;
    if (std::fabs(target_m - x_) > 4 * window) {
      positioned_ = false;  // drifted or overshot: go again
      if (retries_ < 7) ++retries_;
      return false;
    }
    return rest_s_ >= cfg_.settle_s;
  }

  void begin_positioning() {
    positioned_ = false;
    rest_s_ = 0;
    boost_ = 0;
    retries_ = 0;
    approach_side_ = 0;
  }

  // ---- 1. movement test --------------------------------------------------------------
  Real settle_start() {
    if (phase_time_s_ < cfg_.settle_s) return 0;
    const Real margin = cfg_.end_zone_m;
    if (x_ < cfg_.soft_min_m + margin || x_ > cfg_.soft_max_m - margin) {
      fail(CommissioningError::start_outside_range);
      return 0;
    }
    x_start_ = x_;
    f_start_ = force_;
    pa_start_ = pa_max_ = pa_min_ = pa_;
    pb_start_ = pb_max_ = pb_min_ = pb_;
    u_ramp_ = cfg_.test_step;
    moved_ = false;
    enter(Phase::movement_test);
    return u_ramp_;
  }

  void track_pressures() {
    pa_max_ = std::fmax(pa_max_, pa_);
    pa_min_ = std::fmin(pa_min_, pa_);
    pb_max_ = std::fmax(pb_max_, pb_);
    pb_min_ = std::fmin(pb_min_, pb_);
  }

  Real movement_test() {
    track_pressures();
    const Real dx = x_ - x_start_;
    result_.figures.movement_test_travel_m =
        std::fmax(result_.figures.movement_test_travel_m, std::fabs(dx));
    // The positive test command fills chamber A and exhausts B. With pressure sensors,
    // swapped tubing shows as B rising while A does not, before the seal breaks away: the
    // test stops there, so the piston never moves the wrong way.
    if (has_p_ && !moved_ && pb_ - pb_start_ > cfg_.pressure_change_pa &&
        pa_ - pa_start_ < cfg_.pressure_change_pa) {
      fail(CommissioningError::tubing_swapped);
      return 0;
    }
    if (std::fabs(dx) >= cfg_.test_detect_m) {
      moved_ = true;
      motion_sign_ = dx > 0 ? 1 : -1;
      force_change_n_ = force_ - f_start_;
      // What the pulses did to the chambers up to the first counts (the few counts of
      // travel change them by far less): A up and B down is a positive command feeding A.
      fed_a_pa_ = (pa_ - pa_start_) - (pb_ - pb_start_);
      first_move_pos_ = u_ramp_;  // a first figure, for positioning only
      // The pulse that moved it: its part so far, or all of it when it slid in the pause.
      pulse_impulse_ = u_ramp_ * (sub_ == 0 ? sub_time_s_ + dt_ : cfg_.test_pulse_s);
      brake_impulse_ = 0;
      return_impulse_ = 0;
      enter(Phase::movement_settle);
      return brake_test_motion();
    }
    // Pulse (sub 0), then the closed valve (sub 1) and the next, higher pulse.
    sub_time_s_ += dt_;
    if (sub_ == 0) {
      if (sub_time_s_ < cfg_.test_pulse_s) return u_ramp_;
      sub_ = 1;
      sub_time_s_ = 0;
      return 0;
    }
    if (sub_time_s_ < cfg_.test_pause_s) return 0;
    if (u_ramp_ >= cfg_.test_command_max) {
      enter(Phase::movement_settle);  // nothing moved up to the largest pulse
      return 0;
    }
    u_ramp_ = std::fmin(u_ramp_ + cfg_.test_step, cfg_.test_command_max);
    sub_ = 0;
    sub_time_s_ = 0;
    return u_ramp_;
  }

  // Against the test command (whatever the wiring, that opposes the motion the test
  // caused) while the reading still moves the test's way: the moving pulse mirrored, more
  // the faster it moves; a damper that stops the slide without driving it back hard.
  Real brake_test_motion() {
    const Real speed = static_cast<Real>(motion_sign_) * v_;
    if (speed < -cfg_.test_brake_stop_m_s) {
      // Thrown back: return the brake's excess air, the same damper mirrored.
      const Real owed =
          cfg_.test_return_ratio * (brake_impulse_ - pulse_impulse_) - return_impulse_;
      if (!(owed > 0)) return 0;
      const Real extra =
          cfg_.test_brake_ratio * std::fmin(-speed / cfg_.test_brake_full_m_s, Real(1));
      const Real u = std::fmin(std::fmin(u_ramp_ * (1 + extra), Real(1)), owed / dt_);
      return_impulse_ += u * dt_;
      return u;
    }
    if (speed <= cfg_.test_brake_stop_m_s) return 0;
    if (cfg_.test_brake_impulse_ratio > 0 &&
        brake_impulse_ >= cfg_.test_brake_impulse_ratio * pulse_impulse_)
      return 0;
    const Real extra = cfg_.test_brake_ratio * std::fmin(speed / cfg_.test_brake_full_m_s, Real(1));
    const Real u = std::fmin(u_ramp_ * (1 + extra), Real(1));
    brake_impulse_ += u * dt_;
    return -u;
  }

  Real movement_settle() {
    track_pressures();
    result_.figures.movement_test_travel_m =
        std::fmax(result_.figures.movement_test_travel_m, std::fabs(x_ - x_start_));
    // The damper against the test command, then the closed valve.
    if (moved_ && phase_time_s_ < cfg_.test_brake_max_s) return brake_test_motion();
    if (phase_time_s_ < cfg_.settle_s) return 0;
    const CommissioningError verdict = movement_verdict();
    if (verdict != CommissioningError::none) {
      fail(verdict);
      return 0;
    }
    result_.figures.has_pressures = has_p_;
    begin_positioning();
    ramp_dir_ = 1;
    enter(Phase::static_ramp);
    return 0;
  }

  CommissioningError movement_verdict() const {
    if (has_p_) {
      const Real th = cfg_.pressure_change_pa;
      const bool rose = pa_max_ - pa_start_ > th || pb_max_ - pb_start_ > th;
      const bool dropped = pa_start_ - pa_min_ > th || pb_start_ - pb_min_ > th;
      if (!moved_) {
        if (!rose && !dropped) return CommissioningError::valve_not_responding;
        if (!rose) return CommissioningError::supply_missing;
        return CommissioningError::axis_blocked;
      }
      // It moved at the first counts, perhaps before a chamber changed the full threshold:
      // a fed chamber rises at least a little unless the supply is missing.
      const bool rose_some = pa_max_ - pa_start_ > th / 3 || pb_max_ - pb_start_ > th / 3;
      if (!rose_some) return CommissioningError::supply_missing;
      // The chambers' own verdict where it is clear, else the pressure force's change.
      const bool decided = std::fabs(fed_a_pa_) > th / 3;
      const bool force_forward = decided ? fed_a_pa_ > 0 : force_change_n_ > 0;
      if (motion_sign_ > 0) {
        return force_forward ? CommissioningError::none
                             : CommissioningError::pressure_sensors_swapped;
      }
      return force_forward ? CommissioningError::sensor_reversed
                           : CommissioningError::tubing_swapped;
    }
    if (!moved_) return CommissioningError::no_motion;
    return motion_sign_ > 0 ? CommissioningError::none : CommissioningError::direction_reversed;
  }

  // ---- 2. static ramp at mid-stroke, both ways -----------------------------------------
  Real static_ramp() {
    Real u = 0;
    if (sub_ == 0) {  // to mid-stroke and rest
      if (!position_to(at_fraction(Real(0.5)), u)) return u;
      x_ramp_start_ = x_;
      ramp_peak_force_ = force_;
      ramp_moved_ = false;
      u_ramp_ = 0;
      sub_ = 1;
      return 0;
    }
    if (sub_ == 1) {  // ramp until the piston breaks away
      // The pressure force peaks as the seal lets go: the lurch that follows relaxes the
      // chambers before the piston has slid the detection's travel.
      ramp_peak_force_ =
          ramp_dir_ > 0 ? std::fmax(ramp_peak_force_, force_) : std::fmin(ramp_peak_force_, force_);
      const Real travel_m = std::fabs(x_ - x_ramp_start_);
      if (travel_m >= cfg_.static_first_counts_m) {
        Real& first = ramp_dir_ > 0 ? first_move_pos_ : first_move_neg_;
        if (!ramp_moved_) first = u_ramp_;
        ramp_moved_ = true;
      }
      if (travel_m >= (has_p_ ? cfg_.static_detect_m : cfg_.static_detect_without_pressures_m)) {
        Figures& f = result_.figures;
        if (ramp_dir_ > 0) {
          f.breakaway_command_positive = u_ramp_;
          break_pos_ = u_ramp_;
          force_break_pos_ = ramp_peak_force_;
        } else {
          f.breakaway_command_negative = -u_ramp_;
          break_neg_ = u_ramp_;
          force_break_neg_ = ramp_peak_force_;
        }
        sub_ = 2;
        sub_time_s_ = 0;
        return 0;
      }
      u_ramp_ += cfg_.static_ramp_per_s * dt_;
      if (u_ramp_ > cfg_.test_command_max) {
        fail(CommissioningError::identification_failed);
        return 0;
      }
      return static_cast<Real>(ramp_dir_) * u_ramp_;
    }
    // Closed valve: let it stop, then the other way or on to the velocity runs.
    sub_time_s_ += dt_;
    if (sub_time_s_ < cfg_.settle_s) return 0;
    begin_positioning();
    if (ramp_dir_ > 0) {
      ramp_dir_ = -1;
      enter(Phase::static_ramp);
    } else {
      level_ = 0;
      run_dir_ = 1;
      enter(Phase::velocity_run);
    }
    return 0;
  }

  // ---- 3a. velocity runs ---------------------------------------------------------------
  // The first part of the range is for speeding up, the last for braking. The + run goes
  // from 12 % to 80 %, the - run back.
  Real velocity_run() {
    Real u = 0;
    const Real dir = static_cast<Real>(run_dir_);
    // The timed stretch late in the run, where the speed has come closest to its steady
    // value (K_v is the steady speed per command): 45-75 % of the range.
    const Real start = at_fraction(run_dir_ > 0 ? Real(0.12) : Real(0.88));
    const Real m_begin = at_fraction(run_dir_ > 0 ? Real(0.45) : Real(0.55));
    const Real m_end = at_fraction(run_dir_ > 0 ? Real(0.75) : Real(0.25));
    const Real brake_at = at_fraction(run_dir_ > 0 ? Real(0.8) : Real(0.2));
    switch (sub_) {
      case 0:  // to the start and rest
        if (!position_to(start, u)) return u;
        // The run gets its own timeout_s: a weak valve takes most of it to position.
        phase_time_s_ = 0;
        run_command_ = command_for_speed(dir * cfg_.velocity_levels_m_s[level_]);
        x_run_start_ = x_;
        measured_ = false;
        accelerating_ = false;
        sub_ = 1;
        return run_command_;
      case 1: {  // driving at the level's command
        // A command the valve does not answer (figures taken while the axis still drifted,
        // after a restart) raises itself until the piston slides; the level keeps the one
        // it then holds.
        if (sub_time_s_ == 0 && !accelerating_ && dir * (x_ - x_run_start_) < cfg_.fit_detect_m &&
            phase_time_s_ > cfg_.settle_s)
          run_command_ = clamp1(run_command_ + dir * cfg_.positioning_boost_per_s * dt_);
        // The speeding up, from the first slide to the timed stretch: with pressures the
        // force's impulse there against the speed gained (the moving mass, finish()).
        if (!accelerating_ && sub_time_s_ == 0 && dir * (x_ - x_run_start_) >= cfg_.fit_detect_m) {
          accelerating_ = true;
          acc_t_s_ = 0;
          acc_x_m_ = x_;
          acc_v_m_s_ = slow_speed();
          acc_impulse_ = 0;
        } else if (accelerating_) {
          acc_t_s_ += dt_;
          acc_impulse_ += force_ * dt_;
        }
        if (dir * (x_ - m_begin) >= 0 && sub_time_s_ == 0) {
          if (accelerating_)
            record_stretch(run_dir_ > 0 ? level_ : kLevels + level_, acc_t_s_, x_ - acc_x_m_,
                           slow_speed() - acc_v_m_s_, acc_impulse_);
          accelerating_ = false;
          v_m_begin_ = slow_speed();
          t_m_begin_ = time_s_;
          x_m_begin_ = x_;
          force_sum_ = 0;
          force_count_ = 0;
          sub_time_s_ = dt_;
        } else if (sub_time_s_ > 0) {
          sub_time_s_ += dt_;
          force_sum_ += force_;
          ++force_count_;
        }
        if (dir * (x_ - m_end) >= 0 && !measured_) {
          measured_ = true;
          const Real duration_s = time_s_ - t_m_begin_;
          const Real v = (x_ - x_m_begin_) / duration_s;
          const Real mean_force_n =
              force_count_ > 0 ? force_sum_ / static_cast<Real>(force_count_) : Real(0);
          record_level(v, mean_force_n);
          record_stretch((run_dir_ > 0 ? level_ : kLevels + level_) + 2 * kLevels, duration_s,
                         x_ - x_m_begin_, slow_speed() - v_m_begin_, mean_force_n * duration_s);
        }
        if (dir * (x_ - brake_at) >= 0) {
          sub_ = 2;
          return -dir * cfg_.brake_command;
        }
        return run_command_;
      }
      default:  // braking to half the speed (the air springs do the rest), then the next run
        if (dir * v_ > cfg_.velocity_levels_m_s[level_] / 2) return -dir * cfg_.brake_command;
        if (dir * v_ > 0) return 0;
        begin_positioning();
        if (run_dir_ > 0) {
          run_dir_ = -1;
        } else {
          run_dir_ = 1;
          ++level_;
        }
        if (level_ == kLevels) {
          if (!fit_velocity_lines()) {
            fail(CommissioningError::identification_failed);
            return 0;
          }
          enter(Phase::burst);
          return 0;
        }
        enter(Phase::velocity_run);
        return 0;
    }
  }

  // The speed over the reading history (14 ms): steadier than v_ for the speed gained.
  Real slow_speed() const {
    if (history_count_ < kHistory) return v_;
    return (history_[0] - history_[kHistory - 1]) / (static_cast<Real>(kHistory - 1) * dt_);
  }

  void record_stretch(int i, Real duration_s, Real travel_m, Real speed_gained_m_s,
                      Real impulse_n_s) {
    Stretch& s = stretches_[i];
    s.duration_s = duration_s;
    s.travel_m = travel_m;
    s.speed_gained_m_s = speed_gained_m_s;
    s.impulse_n_s = impulse_n_s;
    s.sign = static_cast<Real>(run_dir_);
    s.valid = duration_s > 0;
  }

  void record_level(Real v, Real force) {
    Figures& f = result_.figures;
    if (run_dir_ > 0) {
      f.command_positive[level_] = run_command_;
      f.velocity_positive_m_s[level_] = v;
      force_pos_[level_] = force;
    } else {
      f.command_negative[level_] = run_command_;
      f.velocity_negative_m_s[level_] = v;
      force_neg_[level_] = force;
    }
  }

  // v = slope (u - zero) per direction; zero is where the line leaves the overlap.
  static bool line_fit(const Real (&u)[kLevels], const Real (&v)[kLevels], Real& slope,
                       Real& zero) {
    LeastSquares<Real, 2> ls;
    for (int i = 0; i < kLevels; ++i) {
      const Real row[2] = {Real(1), u[i]};
      ls.add(row, v[i]);
    }
    Real p[2];
    if (!ls.solve(p) || p[1] == 0) return false;
    slope = p[1];
    zero = -p[0] / p[1];
    return true;
  }

  bool fit_velocity_lines() {
    Figures& f = result_.figures;
    if (!line_fit(f.command_positive, f.velocity_positive_m_s, slope_pos_, zero_pos_) ||
        !line_fit(f.command_negative, f.velocity_negative_m_s, slope_neg_, zero_neg_) ||
        !(slope_pos_ > 0) || !(slope_neg_ > 0) || !(zero_pos_ > zero_neg_))
      return false;
    have_velocity_line_ = true;
    f.overlap_positive = zero_pos_;
    f.overlap_negative = -zero_neg_;
    f.overlap = (zero_pos_ - zero_neg_) / 2;
    f.null_offset = (zero_pos_ + zero_neg_) / 2;
    // The model's K_v is per unit command beyond the overlap rescaled to [0, 1].
    f.velocity_gain_positive_m_s = slope_pos_ * (1 - f.overlap);
    f.velocity_gain_negative_m_s = slope_neg_ * (1 - f.overlap);
    if (has_p_) fit_friction();
    return true;
  }

  // The runs' equation of motion in integrated form, one row per stretch (each run's
  // speeding up from the first slide to the timed stretch, and the timed stretch itself):
  //   (1/T) integral F dt = F_load + F_c sign(v) + c (dx/T) + M (dv/T)
  // with the pressure force F: the load, Coulomb and viscous friction and the moving mass
  // at once. A run still speeding up in its timed stretch is no error of the friction.
  void fit_friction() {
    Figures& f = result_.figures;
    LeastSquares<Real, 4> ls;
    int rows = 0;
    for (const Stretch& st : stretches_) {
      if (!st.valid) continue;
      const Real row[4] = {Real(1), st.sign, st.travel_m / st.duration_s,
                           st.speed_gained_m_s / st.duration_s};
      ls.add(row, st.impulse_n_s / st.duration_s);
      ++rows;
    }
    Real p[4];
    if (rows < 6 || !ls.solve(p)) return;
    f.load_force_n = p[0];
    f.coulomb_friction_n = p[1];
    f.viscous_friction_n_s_per_m = p[2];
    // p[3], the mass, reads 25-60 % low on the campaign's twins (the speed gained from the
    // first counts is not yet resolved well enough): the mass stays the burst's.
  }

  // ---- 3b. full-command burst at mid-stroke --------------------------------------------
  Real burst() {
    Real u = 0;
    Figures& f = result_.figures;
    switch (sub_) {
      case 0:
        if (!position_to(at_fraction(Real(0.4)), u)) return u;
        x_burst_start_ = x_;
        driven_.reset();
        sub_ = 1;
        sub_time_s_ = 0;
        return cfg_.burst_command;
      case 1:
        sub_time_s_ += dt_;
        f.max_acceleration_m_s2 = std::fmax(f.max_acceleration_m_s2, a_);
        burst_sample();
        // A small valve hardly moves a heavy or stiff-sealed axis in burst_s: it goes on
        // until the piston has travelled burst_min_travel_m (or burst_max_s), so that the
        // fit sees the motion it needs.
        if (x_ - x_burst_start_ < cfg_.burst_max_travel_m / 2 &&
            (sub_time_s_ < cfg_.burst_s ||
             (x_ - x_burst_start_ < cfg_.burst_min_travel_m && sub_time_s_ < cfg_.burst_max_s)))
          return cfg_.burst_command;
        sub_ = 2;
        return -cfg_.burst_command;
      case 2:
        f.max_deceleration_m_s2 = std::fmax(f.max_deceleration_m_s2, -a_);
        if (v_ > 0) {
          burst_sample();
          return -cfg_.burst_command;
        }
        if (has_p_) {
          Real m = 0;
          if (driven_.mass_kg(m)) burst_mass_kg_ = m;
        }
        sub_ = 3;
        sub_time_s_ = 0;
        return 0;
      default:
        // The deceleration peak can come a tick after the turn (6 ms estimate).
        f.max_deceleration_m_s2 = std::fmax(f.max_deceleration_m_s2, -a_);
        sub_time_s_ += dt_;
        // The full reverse command that stopped it left the chambers far from balance: a
        // heavy vertical load would fall on a closed valve. A damper (the command for the
        // opposite of the present speed) holds it until it is at rest.
        if (sub_time_s_ < cfg_.settle_s || std::fabs(v_) > cfg_.burst_damp_speed_m_s) {
          if (std::fabs(v_) > cfg_.burst_damp_speed_m_s && sub_time_s_ < cfg_.timeout_s / 2)
            return command_for_speed(-v_);
          return 0;
        }
        point_ = 0;
        begin_positioning();
        enter(Phase::response);
        return 0;
    }
  }

  // The burst's strong acceleration and braking, with the pressure force: the mass (one
  // direction of motion, so the Coulomb friction is a constant of the fit).
  void burst_sample() {
    if (has_p_ && x_ - x_burst_start_ >= cfg_.fit_detect_m) driven_.add(x_, force_, true, dt_);
  }

  // ---- 3c. responses at three positions -----------------------------------------------
  // From rest a constant command; from the moment the piston slides the driven motion
  // (with pressures: the mass) until fit_travel_m or fit_time_s; then the valve closes and
  // the piston coasts on its air springs to a stop (the natural frequency; with pressures
  // the stiffness). Towards the middle of the range.
  Real response() {
    static constexpr Real kFractions[kPoints] = {Real(0.25), Real(0.5), Real(0.75)};
    const Real dir = kFractions[point_] > Real(0.6) ? Real(-1) : Real(1);
    const Real centre = at_fraction(kFractions[point_]);
    const Real start_m = centre - dir * cfg_.fit_travel_m / 2;
    Real u = 0;
    switch (sub_) {
      case 0: {
        // First response_approach_m short of the start, so that the piston comes to rest
        // there moving the response's way: the chambers then rest as the driven motion
        // keeps them (the fed one high), and the driven transient sees the air spring of
        // the rest state it is compared with.
        const Real lo = cfg_.soft_min_m + cfg_.end_zone_m / 2;
        const Real hi = cfg_.soft_max_m - cfg_.end_zone_m / 2;
        Real before_m = start_m - dir * cfg_.response_approach_m;
        before_m = before_m < lo ? lo : (before_m > hi ? hi : before_m);
        if (cfg_.response_approach_m > 0 && dir * (start_m - before_m) > 0 &&
            !position_to(before_m, u))
          return u;
        begin_positioning();
        sub_ = 1;
        return 0;
      }
      case 1:
        if (!position_to(start_m, u)) return u;
        pulse_command_ = command_for_speed(dir * fit_speed_m_s());
        x_fit_start_ = x_;
        pa_rest_ = pa_;
        pb_rest_ = pb_;
        driven_.reset();
        coast_.reset();
        long_fit_ = false;
        coast_pa_sum_ = coast_pb_sum_ = coast_x_sum_ = 0;
        sub_ = 2;
        sub_time_s_ = 0;
        return pulse_command_;
      case 2:
        // Past the seals' presliding creep and their Stribeck region, where the bristles'
        // damping would read as extra mass: the fit starts once the piston slides at
        // fit_start_fraction of the speed.
        if (std::fabs(x_ - x_fit_start_) < cfg_.fit_detect_m ||
            dir * v_ < cfg_.fit_start_fraction * fit_speed_m_s())
          return pulse_command_;
        sub_ = 3;
        sub_time_s_ = 0;
        [[fallthrough]];
      case 3: {
        sub_time_s_ += dt_;
        driven_.add(x_, force_, has_p_, dt_);
        const Real travel = std::fabs(x_ - x_fit_start_);
        if (!long_fit_) {
          if (travel < cfg_.fit_travel_m && sub_time_s_ < cfg_.fit_time_s) return pulse_command_;
          // The window's end: a slow air spring gets the longer window (fit_min_phase_rad).
          Real w2 = 0;
          long_fit_ = cfg_.fit_min_phase_rad > 0 && driven_.natural_frequency_squared(w2) &&
                      std::sqrt(w2) * sub_time_s_ < cfg_.fit_min_phase_rad;
          if (long_fit_) return pulse_command_;
        } else if (travel < cfg_.fit_long_travel_m && sub_time_s_ < cfg_.fit_long_time_s) {
          return pulse_command_;
        }
        sub_ = 4;
        sub_time_s_ = 0;
        return 0;
      }
      case 4: {  // coasting; the spool needs a few ms to close
        sub_time_s_ += dt_;
        if (sub_time_s_ < cfg_.spool_close_s) return 0;
        const bool stopped = coast_.samples() > 2 && dir * v_ <= 0;
        if (!stopped && sub_time_s_ < cfg_.fit_time_s) {
          coast_.add(x_, force_, has_p_, dt_);
          coast_pa_sum_ += pa_;
          coast_pb_sum_ += pb_;
          coast_x_sum_ += x_;
          return 0;
        }
        finish_point(centre);
        sub_ = 5;
        sub_time_s_ = 0;
        return 0;
      }
      default:
        sub_time_s_ += dt_;
        if (sub_time_s_ < cfg_.settle_s) return 0;
        ++point_;
        begin_positioning();
        if (point_ == kPoints) {
          finish();
          return 0;
        }
        enter(Phase::response);
        return 0;
    }
  }

  Real fit_speed_m_s() const {
    return has_p_ ? cfg_.fit_speed_m_s : cfg_.fit_speed_without_pressures_m_s;
  }

  void finish_point(Real position_m) {
    FrequencyPoint<Real>& p = result_.figures.frequency[point_];
    p.position_m = position_m;
    // Without pressures from the driven transient (the coast of a light axis is a few
    // samples long); with them w_n = sqrt(K/M) once the mass is known (finish()).
    Real w2 = 0;
    if (driven_.natural_frequency_squared(w2)) p.natural_frequency_rad_s = std::sqrt(w2);
    Real rate = 0;
    damping_rate_[point_] = driven_.damping_rate_per_s(rate) ? rate : Real(0);
    response_start_m_[point_] = x_fit_start_;
    if (has_p_) {
      Real k = 0;
      if (coast_.stiffness_n_per_m(k)) p.stiffness_n_per_m = k * rest_pressure_ratio();
      Real m = 0;
      if (driven_.mass_kg(m)) response_mass_kg_[point_] = m;
    }
  }

  // The air spring K = n (p_a A_a^2/V_a + p_b A_b^2/V_b) was measured at the coast's
  // pressures and mean position; the figure is the axis's at rest where the response
  // started (the frequency it rings at there; the driven transient measures that one
  // without pressure sensors). This ratio brings the measurement there (the data sheet's
  // geometry; the polytropic index cancels).
  Real rest_pressure_ratio() const {
    const int n = coast_.samples();
    if (n == 0) return 1;
    const Real x = coast_x_sum_ / static_cast<Real>(n);
    const Real pa = coast_pa_sum_ / static_cast<Real>(n);
    const Real pb = coast_pb_sum_ / static_cast<Real>(n);
    const Real measured = spring_sum(pa, pb, x);
    return measured > 0 ? spring_sum(pa_rest_, pb_rest_, x_fit_start_) / measured : Real(1);
  }

  // p_a A_a^2/V_a + p_b A_b^2/V_b at position x (the data sheet's geometry).
  Real spring_sum(Real pa, Real pb, Real x) const {
    const auto& m = cfg_.nominal;
    const auto areas = control::piston_areas(m);
    const Real area_a = areas.a_m2;
    const Real area_b = areas.b_m2;
    return pa * area_a * area_a / (m.dead_volume_a_m3 + area_a * x) +
           pb * area_b * area_b / (m.dead_volume_b_m3 + area_b * (m.stroke_m - x));
  }

  // ---- 4. the result -----------------------------------------------------------------
  // The median of the positive values (1 when there is one, 0 when none): `out` is it.
  static int median_of_positive(const Real (&values)[kPoints], Real& out) {
    Real v[kPoints];
    int n = 0;
    for (const Real x : values)
      if (x > 0) v[n++] = x;
    for (int i = 1; i < n; ++i)
      for (int j = i; j > 0 && v[j - 1] > v[j]; --j) {
        const Real t = v[j];
        v[j] = v[j - 1];
        v[j - 1] = t;
      }
    if (n == 0) return 0;
    out = n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
    return 1;
  }

  // Without pressure sensors: a position whose damping rate is far below the others'
  // missed the transient (fit_damping_ratio_min); its frequency becomes the mean of the
  // others' over the data sheet's air spring there (sqrt of the model's stiffness; the
  // rest pressures' level is unknown, the shape along the stroke is the geometry's).
  void replace_missed_transients() {
    if (has_p_ || !(cfg_.fit_damping_ratio_min > 0)) return;
    Figures& f = result_.figures;
    Real median = 0;
    if (median_of_positive(damping_rate_, median) == 0) return;
    bool missed[kPoints] = {};
    Real scale_sum = 0;
    int good = 0;
    for (int i = 0; i < kPoints; ++i) {
      const Real shape = air_spring_shape(f.frequency[i].position_m);
      missed[i] = damping_rate_[i] < cfg_.fit_damping_ratio_min * median;
      if (!missed[i] && f.frequency[i].natural_frequency_rad_s > 0 && shape > 0) {
        scale_sum += f.frequency[i].natural_frequency_rad_s / shape;
        ++good;
      }
    }
    if (good == 0) return;
    for (int i = 0; i < kPoints; ++i)
      if (missed[i])
        f.frequency[i].natural_frequency_rad_s =
            scale_sum / static_cast<Real>(good) * air_spring_shape(f.frequency[i].position_m);
  }

  Real air_spring_shape(Real position_m) const {
    const Real k = control::operating_point(cfg_.nominal, position_m).stiffness_n_per_m;
    return k > 0 ? std::sqrt(k) : Real(0);
  }

  // The direction each response drives (towards the middle of the range).
  static int response_direction(int point) { return point == kPoints - 1 ? -1 : 1; }

  // Without pressure sensors: the mass that makes the air spring the chambers rest at ring
  // at the measured frequency. The approach in the response's own direction leaves them at
  // that direction's steady-motion pressures (steady_flow.hpp, from the measured K_v and the
  // conductance), which sit well above mid-pressure in the fed chamber: the data sheet's
  // mid-pressure air spring put the mass 30-40 % low. The median over the positions.
  Real mass_from_rest_air_spring(Real conductance) const {
    const Figures& f = result_.figures;
    const auto& m = cfg_.nominal;
    Real masses[kPoints] = {};
    for (int i = 0; i < kPoints; ++i) {
      const Real w = f.frequency[i].natural_frequency_rad_s;
      const int dir = response_direction(i);
      const Real kv = dir > 0 ? f.velocity_gain_positive_m_s : f.velocity_gain_negative_m_s;
      const auto p = steady_pressures(m, kv, dir, conductance);
      if (!(w > 0) || !p.valid) continue;
      const Real k = m.polytropic_index * spring_sum(p.pa_pa, p.pb_pa, response_start_m_[i]);
      masses[i] = k / (w * w);
    }
    Real mass = 0;
    return median_of_positive(masses, mass) ? mass : Real(0);
  }

  // Without pressure sensors: the force the static ramps built beyond the overlap at the
  // force rate kq_n_s (per unit command beyond it), K_q (u_b - u_0)^2 / (2 r) each way (a
  // linear ramp from zero at rate r), the mean of the two. It counts from the force the
  // piston rested with, which stiction leaves anywhere in +-F_static: a rough figure.
  Real ramp_force_n(Real kq_n_s) const {
    const Real ov = result_.figures.overlap;
    const Real r = cfg_.static_ramp_per_s / (1 - ov);
    const Real up = std::fmax((break_pos_ - zero_pos_) / (1 - ov), Real(0));
    const Real un = std::fmax((break_neg_ + zero_neg_) / (1 - ov), Real(0));
    return kq_n_s * (up * up + un * un) / (2 * r) / 2;
  }

  void finish() {
    Figures& f = result_.figures;
    const auto& nominal = cfg_.nominal;
    replace_missed_transients();
    const auto mid = control::operating_point(nominal, at_fraction(Real(0.5)));
    // Breakaway friction: from the pressures, else the force the ramp built beyond the
    // overlap: K_q (u_b - u_0)^2 / (2 r) each way (a linear ramp from zero at rate r). That
    // one counts from the force the piston rested with, which stiction leaves anywhere in
    // +-F_static: a rough figure (docs/commissioning.md).
    if (has_p_) {
      // F_break = F_load +- F_static: the load cancels in the difference.
      f.breakaway_friction_n = (force_break_pos_ - force_break_neg_) / 2;
    } else {
      f.breakaway_friction_n =
          ramp_force_n((f.velocity_gain_positive_m_s + f.velocity_gain_negative_m_s) / 2 *
                       mid.stiffness_n_per_m);
    }
    // The valve's conductance from the steady motion of both directions: their pressure
    // forces differ by twice the sliding friction (with pressures Coulomb and viscous at the
    // middle level's speed, else the breakaway figure; the difference is steep in the
    // conductance, so the rough friction costs little). 0: no solution (the mid-pressure
    // scaling below is used).
    const Real sliding_n =
        f.coulomb_friction_n > 0
            ? f.coulomb_friction_n + f.viscous_friction_n_s_per_m * cfg_.velocity_levels_m_s[1]
            : f.breakaway_friction_n;
    conductance_ = conductance_from_steady_motion(nominal, f.velocity_gain_positive_m_s,
                                                  f.velocity_gain_negative_m_s, sliding_n);
    // Without pressure sensors the ramp's force is the model's force rate times the time
    // integral of the opening beyond the overlap: the steady speed per command times the
    // mid-pressure stiffness (the figure above) is about 37 % below the force rate of the
    // valve's own conductance, which the steady motion just gave. The two depend on each
    // other only weakly (the force difference is steep in the conductance): twice round.
    for (int i = 0;
         i < 2 && !has_p_ && cfg_.breakaway_force_rate_from_conductance && conductance_ > 0; ++i) {
      control::PneumaticAxisModel<Real> m = nominal;
      m.valve_conductance_m3_per_s_pa = conductance_;
      f.breakaway_friction_n =
          ramp_force_n(control::operating_point(m, x_ramp_start_).force_rate_n_per_s);
      const Real c =
          conductance_from_steady_motion(nominal, f.velocity_gain_positive_m_s,
                                         f.velocity_gain_negative_m_s, f.breakaway_friction_n);
      if (!(c > 0)) break;
      conductance_ = c;
    }
    // With pressures: the mass of the driven fits, w_n from the measured stiffness.
    // Without: the mass that makes the rest air spring ring at the measured frequency (the
    // data sheet's mid-pressure one where the conductance has no solution).
    // A point without a fit stays 0 (not identified); so does the mass without any, and
    // the model keeps the nominal mass.
    // With pressures the burst's mass (the strongest acceleration the routine makes);
    // where its fit fails (a small valve), the median of the responses' driven fits.
    Real sum = 0;
    int n = 0;
    if (has_p_ && burst_mass_kg_ > 0) {
      sum = burst_mass_kg_;
      n = 1;
    } else if (has_p_) {
      n = median_of_positive(response_mass_kg_, sum);
    } else if (conductance_ > 0 && cfg_.rest_air_spring_mass) {
      sum = mass_from_rest_air_spring(conductance_);
      n = sum > 0 ? 1 : 0;
    }
    for (int i = 0; i < kPoints && !has_p_ && n == 0; ++i) {
      const FrequencyPoint<Real>& p = f.frequency[i];
      if (p.natural_frequency_rad_s > 0) {
        const Real k = control::operating_point(nominal, p.position_m).stiffness_n_per_m;
        sum += k / (p.natural_frequency_rad_s * p.natural_frequency_rad_s);
        ++n;
      }
    }
    f.moving_mass_kg = n > 0 ? sum / static_cast<Real>(n) : Real(0);
    f.mass_from_pressures = has_p_ && n > 0;
    if (has_p_ && n > 0)
      for (auto& p : f.frequency)
        if (p.stiffness_n_per_m > 0)
          p.natural_frequency_rad_s = std::sqrt(p.stiffness_n_per_m / f.moving_mass_kg);

    control::PneumaticAxisModel<Real>& m = result_.model;
    if (f.moving_mass_kg > 0) m.moving_mass_kg = f.moving_mass_kg;
    m.valve_overlap = f.overlap;
    m.friction_n = f.coulomb_friction_n > 0 ? f.coulomb_friction_n : f.breakaway_friction_n;
    // The breakaway figure is the model's static friction (0, unknown, when the ramps gave
    // none): within 20 % with pressure sensors, rough without (docs/commissioning.md).
    m.static_friction_n = f.breakaway_friction_n > 0 ? f.breakaway_friction_n : Real(0);
    // The valve conductance of the steady motion; without a solution the one that gives
    // the model's mid-pressure linearization the measured velocity gain (about a third low).
    const Real kv = (f.velocity_gain_positive_m_s + f.velocity_gain_negative_m_s) / 2;
    if (conductance_ > 0 && cfg_.steady_flow_conductance)
      m.valve_conductance_m3_per_s_pa = conductance_;
    else if (mid.velocity_gain_m_s > 0)
      m.valve_conductance_m3_per_s_pa *= kv / mid.velocity_gain_m_s;
    if (!control::valid(m)) return fail(CommissioningError::identification_failed);
    result_.status = CommissioningStatus::done;
    phase_ = Phase::finished;
  }

  CommissioningConfig<Real> cfg_{};
  CommissioningResult<Real> result_{};
  Phase phase_ = Phase::idle;
  int sub_ = 0;
  Real sub_time_s_ = 0;
  Real phase_time_s_ = 0;
  // Reading and estimates.
  bool first_tick_ = true;
  std::uint32_t last_us_ = 0;
  Real dt_ = 0, time_s_ = 0;
  Real x_ = 0, v_ = 0, a_ = 0;
  bool has_p_ = false;
  Real pa_ = 0, pb_ = 0, force_ = 0;
  Real history_[kHistory] = {};
  int history_count_ = 0;
  // Positioning.
  bool positioned_ = false;
  Real rest_s_ = 0;
  Real boost_ = 0;         // added to the positioning command while it does not move
  int retries_ = 0;        // overshoots of this positioning
  int approach_side_ = 0;  // the target's side of the piston at the last tick
  // Movement test.
  Real x_start_ = 0, f_start_ = 0;
  Real pa_start_ = 0, pa_max_ = 0, pa_min_ = 0, pb_start_ = 0, pb_max_ = 0, pb_min_ = 0;
  Real u_ramp_ = 0;
  bool moved_ = false;
  int motion_sign_ = 0;
  Real force_change_n_ = 0, fed_a_pa_ = 0;
  Real pulse_impulse_ = 0, brake_impulse_ = 0, return_impulse_ = 0;  // integrals of |u| (s)
  // Static ramp.
  int ramp_dir_ = 1;
  Real x_ramp_start_ = 0;
  Real break_pos_ = 0, break_neg_ = 0;  // magnitudes
  Real force_break_pos_ = 0, force_break_neg_ = 0;
  Real ramp_peak_force_ = 0;  // the ramp's largest pressure force in its direction
  // The commands where the reading first moved (the movement test's, then the ramps'), the
  // base of the speed guesses before the velocity line exists.
  Real first_move_pos_ = 0, first_move_neg_ = 0;
  bool ramp_moved_ = false;
  // Velocity runs.
  int level_ = 0, run_dir_ = 1;
  Real run_command_ = 0, x_run_start_ = 0;
  Real t_m_begin_ = 0, x_m_begin_ = 0, force_sum_ = 0;
  int force_count_ = 0;
  Real force_pos_[kLevels] = {}, force_neg_[kLevels] = {};
  bool have_velocity_line_ = false;
  Real slope_pos_ = 0, zero_pos_ = 0, slope_neg_ = 0, zero_neg_ = 0;
  bool measured_ = false;
  // Per run (+ levels, then - levels): its speeding up, then its timed stretch.
  struct Stretch {
    Real duration_s = 0, travel_m = 0, speed_gained_m_s = 0, impulse_n_s = 0, sign = 0;
    bool valid = false;
  };
  Stretch stretches_[4 * kLevels] = {};
  bool accelerating_ = false;
  Real acc_t_s_ = 0, acc_x_m_ = 0, acc_v_m_s_ = 0, acc_impulse_ = 0, v_m_begin_ = 0;
  DrivenFit<Real> driven_;
  CoastFit<Real> coast_;
  // Burst and free responses.
  Real x_burst_start_ = 0;
  int point_ = 0;
  Real pulse_command_ = 0, x_fit_start_ = 0;
  Real burst_mass_kg_ = 0;
  Real coast_pa_sum_ = 0, coast_pb_sum_ = 0, coast_x_sum_ = 0;
  Real pa_rest_ = 0, pb_rest_ = 0;  // at the response's start
  Real response_mass_kg_[kPoints] = {};
  Real damping_rate_[kPoints] = {};      // the driven fits' c/M + lambda (1/s)
  Real response_start_m_[kPoints] = {};  // where each driven response started from rest
  Real conductance_ = 0;                 // from the steady motion (0: no solution)
  bool long_fit_ = false;                // this response's drive runs the longer window
};

}  // namespace servopneu::fw::commissioning
