#pragma once
// The unit's own positioning law (law_name "product_smc"): a sliding mode controller on
// the Profile Position demand, its gains scheduled from the nominal axis model, with
// feed-forward, valve-overlap compensation and an end-game that reaches and holds the
// last count. Every part can be switched off on its own (docs/control.md, "Its parts and their
// switches"):
//
//   y, v, a  = alpha-beta-gamma filter of the position reading (own filter: the law must
//              not depend on which estimator the unit runs for the other laws); with
//              speed_window on, every part but the sliding line reads v from the
//              adaptive window instead (estimation/adaptive_window_speed.hpp)
//   g        = scheduled_gains(model, y)                        smc_schedule.hpp
//   r_w      = rolloff_factor(w_n): k_s, the damping and the     smc_schedule.hpp
//              breakaway brake times r_w at a stiff air spring,
//              lambda divided by it
//   s        = e' + clamp(lambda*e, +-v_approach)               sliding line, m/s
//   u_ff     = (y_d' + jerk_gain*y_d''') / K_v                  feed-forward of the profile
//   u_smc    = (k_s*s)/K_v + damping_gain*e''                   reaching (linear layer) and
//                                                               air-spring damping
//   u        = dead_zone_compensate(r * (u_ff + u_smc + creep))   overlap compensation, r the
//                                                               per-direction flow gain from
//                                                               the chamber pressures
//                                                               (smc_flow_gain.hpp, off: 1),
//                                                               without them from the load
//                                                               (smc_load_pressures) and v/u
//   hold     : u = 0 on the target count                        smc_endgame.hpp
//              after taking back the force built up at rest    smc_hold_relief.hpp
//
// On the line (s = 0) the error decays with the time constant 1/lambda; lambda is
// bandwidth_ratio times the air-spring frequency at the piston's position, so the law is as
// stiff as the axis allows there (stiffer near the ends, softer with payload) instead of
// one tuning for mid-stroke. The clamp of lambda*e bounds the approach speed when the
// demand jumps (a raw step), so that the piston decelerates along the line instead of
// being driven into overshoot.
#include <cmath>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/smc_aim.hpp"
#include "firmware/control/smc_braking.hpp"
#include "firmware/control/smc_breakaway_pulse.hpp"
#include "firmware/control/smc_crawl.hpp"
#include "firmware/control/smc_creep_pause.hpp"
#include "firmware/control/smc_creep_schedule.hpp"
#include "firmware/control/smc_demand_warp.hpp"
#include "firmware/control/smc_endgame.hpp"
#include "firmware/control/smc_fine_pulse.hpp"
#include "firmware/control/smc_flow_gain.hpp"
#include "firmware/control/smc_hold_relief.hpp"
#include "firmware/control/smc_hold_trim.hpp"
#include "firmware/control/smc_load_pressures.hpp"
#include "firmware/control/smc_lurch.hpp"
#include "firmware/control/smc_observed_valve.hpp"
#include "firmware/control/smc_ring_guard.hpp"
#include "firmware/control/smc_schedule.hpp"
#include "firmware/control/smc_speed_gain_learner.hpp"
#include "firmware/control/smc_stuck_build.hpp"
#include "firmware/estimation/adaptive_window_speed.hpp"
#include "firmware/estimation/alpha_beta_gamma.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct ProductSmcParams {
  PneumaticAxisModel<Real> model{};
  ScheduleParams<Real> schedule{};
  EndgameParams<Real> endgame{};
  BrakingParams<Real> braking{};
  FinePulseParams<Real> fine{};
  HoldReliefParams<Real> relief{};
  // In the hold, a small force rate back onto the target's count (smc_hold_trim.hpp).
  HoldTrimParams<Real> hold_trim{};
  AimParams<Real> aim{};
  FlowGainParams<Real> flow_gain{};
  // Without pressure sensors: the same per-direction scale learned from v/u while sliding.
  SpeedGainLearnerParams<Real> learned_gain{};
  // One reverse pulse when a piston that rested near the target breaks away.
  BreakawayPulseParams<Real> breakaway_pulse{};
  // Closed centre while the piston creeps towards the target near it (smc_creep_pause.hpp).
  CreepPauseParams<Real> creep_pause{};
  // After the profile the line asks for at least a crawl speed (smc_crawl.hpp).
  CrawlParams<Real> crawl{};
  // The creep scaled to the model's valve force rate (smc_creep_schedule.hpp).
  CreepScheduleParams<Real> creep_schedule{};
  // The load the axis carries (spring, inclination), as the unit is told it, and the flow
  // gain per direction predicted from it without pressure sensors (smc_load_pressures.hpp).
  AxisLoad<Real> load{};
  LoadPressuresParams<Real> load_flow_gain{};
  // The reaching bandwidth lowered while the command rings (smc_ring_guard.hpp).
  RingGuardParams<Real> ring_guard{};
  // The demand's clock held while the piston sticks behind it (smc_demand_warp.hpp).
  DemandWarpParams<Real> demand_warp{};
  // The gains scheduled from the valve the profile shows (smc_observed_valve.hpp).
  ObservedValveParams<Real> observed_valve{};
  // The end-game's lurches (smc_lurch.hpp): the breakaway pulse from the reading's first
  // counts, the creep scaled down with the error in counts.
  LurchFirstCountsParams<Real> lurch_first_counts{};
  CountCreepParams<Real> count_creep{};
  // The force built fast towards the model's static friction while stuck (smc_stuck_build.hpp).
  StuckBuildParams<Real> stuck_build{};
  // Off by default: on the quick grid the velocity and friction feed-forward from the
  // nominal model made the piston overshoot (docs/product-law-log.md, the ablation).
  bool feedforward = false;
  Real friction_speed_m_s = Real(0.01);  // friction feed-forward builds up over this speed
  Real reaching_gain = Real(8);          // k_s: speed error to speed command, -
  Real approach_speed_m_s = Real(0.3);   // bound of lambda*e
  Real filter_theta = Real(0.4);         // alpha-beta-gamma memory (estimation/)
  // The speed every part of the law but the sliding line reads (the end-game's "at rest" and
  // "moving", the brakes, the pulses): from the adaptive window over the raw reading instead
  // of the filter (estimation/adaptive_window_speed.hpp; max_ticks 0: the filter's). Why: the
  // filter reads each count's step of a creeping piston as a burst of speed (3.8 mm/s with
  // the 0.01 mm encoder), which flips those parts between at rest and moving on every count.
  // Off by default: it trades overshoot and the perturbed twins for accuracy
  // (docs/product-law-log.md, "The speed window").
  estimation::AdaptiveWindowSpeedParams<Real> speed_window{};
  Real overlap_scale = Real(2);     // compensation = overlap_scale * model.valve_overlap
  Real overlap_band = Real(0.002);  // |u| over which the compensation blends in
  Real u_max = Real(1);
  // Bound of the speed loop's gain by the air-spring frequency: k_s*w_n <= this (0: no
  // bound). A light payload raises w_n to where the valve's spool and the 2 ms tick add
  // too much lag for a stiff speed loop (it rings at w_n and runs away), a heavy one
  // leaves w_n low where a stiffer loop is what breaks the friction in time.
  Real reaching_bandwidth_rad_s = Real(300);
  // The reaching bandwidth is lowered in proportion for a model valve of a larger
  // conductance than this (smc_schedule.hpp, bounded_reaching_gain()), m^3/(s Pa); 0: not.
  // The nominal model's valve (the MPYE-5-1/8-HF the bandwidth was set on): on the
  // commissioning campaign's twins the bound halved the moves that ran away by more than
  // 3 mm on seed 1 (12 -> 5) and passed 4 more moves; seed 2 13 of 14 and the same pass
  // rate; the product grids, on the nominal model, are unchanged (docs/commissioning.md).
  Real reaching_bandwidth_conductance = PneumaticAxisModel<Real>{}.valve_conductance_m3_per_s_pa;
  // Overrun brake: a piston that moves away from the demand (it runs ahead of the profile
  // or past the target after a breakaway, e * v < 0, faster than the rest speed, more than
  // a count off) gets this many times the line's speed feedback (-v/K_v) on top, wherever
  // the end-game's breakaway brake does not already act (during the profile, beyond
  // near_band). Why: a stick-slip lurch in the primary move carries the piston past the
  // profile with the force stored above Coulomb friction, and the line's own gain, bounded
  // by reaching_bandwidth, vents it too slowly (docs/product-law-log.md). Scaled down with the
  // line's gain where reaching_bandwidth bounds it. 0: off.
  Real overrun_brake_gain = Real(0);
  // Hold brake: in the hold (valve at its closed centre) a piston that moves faster than
  // the end-game's brake speed has broken away; this many times -v/K_v (through the overlap
  // compensation) brakes it before it leaves the hold band. 0: off (the closed centre).
  // 4 by default since 2026-12-25: on the full product grids the moves above 0.5 mm past
  // 49 -> 39 (47 -> 27 with pressure sensors), overshoot <= 0.1 mm 82.7 -> 85.2 % (84.5 ->
  // 86.8 %), the commissioning campaign 84.5 -> 86.8 % (seed 1) and 90.0 -> 91.5 % (seed 2)
  // (docs/product-law-log.md, "The hold brake on by default").
  Real hold_brake_gain = Real(4);
};

template <typename Real>
constexpr bool valid(const ProductSmcParams<Real>& p) {
  return valid(p.model) && valid(p.schedule) && valid(p.endgame) && valid(p.braking) &&
         valid(p.fine) && valid(p.relief) && valid(p.aim) && valid(p.flow_gain) &&
         valid(p.learned_gain) && valid(p.breakaway_pulse) && valid(p.creep_pause) &&
         valid(p.crawl) && valid(p.creep_schedule) && valid(p.load) && valid(p.load_flow_gain) &&
         valid(p.ring_guard) && valid(p.observed_valve) && p.reaching_gain >= Real(0) &&
         p.reaching_gain < Real(1e3) && p.approach_speed_m_s > Real(0) &&
         p.approach_speed_m_s < Real(100) && p.filter_theta >= Real(0) &&
         p.filter_theta <= Real(0.999) && p.overlap_scale >= Real(0) &&
         p.overlap_scale <= Real(2) && p.overlap_band >= Real(0) && p.overlap_band < Real(1) &&
         p.u_max > Real(0) && p.u_max <= Real(1) && p.friction_speed_m_s > Real(0) &&
         p.friction_speed_m_s < Real(10) && p.reaching_bandwidth_rad_s >= Real(0) &&
         p.reaching_bandwidth_rad_s < Real(1e5) && p.reaching_bandwidth_conductance >= Real(0) &&
         p.reaching_bandwidth_conductance < Real(1) && p.overrun_brake_gain >= Real(0) &&
         p.overrun_brake_gain < Real(1e3) && p.hold_brake_gain >= Real(0) &&
         p.hold_brake_gain < Real(1e3) && valid(p.demand_warp) && valid(p.lurch_first_counts) &&
         valid(p.count_creep) && valid(p.stuck_build) && valid(p.hold_trim) &&
         estimation::AdaptiveWindowSpeed<Real>::valid(p.speed_window);
}

template <typename Real = float>
struct ProductSmcSignals {
  Real s_m_s = 0;
  Real lambda_per_s = 0;
  Real u_ff = 0;
  Real u_smc = 0;
  Real creep = 0;
  Real flow_scale = 1;  // smc_flow_gain.hpp: factor on the command this tick
  bool holding = false;
  bool fine = false;             // the pulse fine positioning owns the valve
  bool relieving = false;        // the hold relief (smc_hold_relief.hpp) owns the valve
  bool breakaway_pulse = false;  // the breakaway pulse (smc_breakaway_pulse.hpp) owns the valve
  bool creep_pause = false;      // the creep pause (smc_creep_pause.hpp) closes the valve
  Real bandwidth_factor = 1;     // the ring guard's factor on the reaching bandwidth
};

template <typename Real = float>
class ProductSmc {
 public:
  using Params = ProductSmcParams<Real>;

  ProductSmc() = default;
  explicit ProductSmc(const Params& p) : params_(p) {}

  Params& params() { return params_; }
  const Params& params() const { return params_; }
  const ProductSmcSignals<Real>& signals() const { return sig_; }

  void reset() {
    primed_ = false;
    endgame_.reset();
    fine_.reset();
    fine_engaged_ = false;
    relief_.reset();
    hold_trim_.reset();
    aim_.reset();
    pressures_.reset();
    learner_.reset();
    breakaway_pulse_.reset();
    creep_pause_.reset();
    ring_guard_.reset();
    demand_warp_.reset();
    observed_valve_.reset();
    stuck_build_.reset();
    was_holding_ = false;
    since_profile_s_ = 0;
    sig_ = {};
  }

  Real update(const ControlInput<Real>& in) {
    line_command_ = false;
    // The law works on the demand as replayed by the held clock (the demand itself when off).
    const Real u_out = compute(demand_warp_.apply(params_.demand_warp, in, learn_v_m_s_));
    ring_guard_.update(params_.ring_guard, u_out, line_command_, in.dt_s);
    // What the valve gave per unit command this tick, for the learned gain (no pressures).
    // On top of the load's prediction it learns what is left: the predicted gain is its nominal.
    const Real kv_m_s = params_.load_flow_gain.learned_on_top
                            ? learn_kv_m_s_ / load_scale(learn_y_m_, u_out)
                            : learn_kv_m_s_;
    learner_.update(params_.learned_gain, params_.flow_gain.max_ratio, learn_v_m_s_, learn_a_m_s2_,
                    kv_m_s, params_.model.valve_overlap, learn_sliding_, u_out, in.dt_s);
    // The nominal K_v: the schedule's is the observed valve's, R times it.
    observed_valve_.update(params_.observed_valve, in.y_d_dot_m_s != Real(0), learn_v_m_s_,
                           learn_kv_m_s_ / observed_valve_.ratio(params_.observed_valve),
                           params_.model.valve_overlap, u_out, in.dt_s);
    return u_out;
  }

 private:
  Real compute(const ControlInput<Real>& in) {
    const Params& p = params_;
    // The middle of the reading's count (smc_endgame.hpp): errors are taken from there.
    const Real reading_offset_m = p.endgame.reading_offset_counts * p.endgame.count_m;
    const Real y_m = in.y_m + reading_offset_m;
    const Real e_reading_m = in.e_m - reading_offset_m;
    if (!primed_) {
      filter_.reset(y_m);
      speed_window_.reset();
      a_d_prev_ = in.y_d_ddot_m_s2;
      primed_ = true;
      last_reading_m_ = in.y_m;
      last_e_reading_m_ = e_reading_m;
    }
    // The reading's step this tick and the error before it (smc_lurch.hpp).
    const Real reading_step_m = in.y_m - last_reading_m_;
    const Real e_before_m = last_e_reading_m_;
    last_reading_m_ = in.y_m;
    last_e_reading_m_ = e_reading_m;
    estimation::AlphaBetaGammaConfig<Real> fc;
    fc.theta = p.filter_theta;
    filter_.configure(fc);
    auto x = filter_.update(y_m, in.dt_s);
    speed_window_.update(p.speed_window, in.y_m, p.endgame.count_m, in.dt_s);
    // The sliding line keeps the filter's speed: with the window's on the line too, the
    // moves overshot more (docs/product-law-log.md, "The speed window").
    const Real v_line_m_s = x.v_m_s;
    x.v_m_s = speed_window_.or_else(p.speed_window, x.v_m_s);
    pressures_.update(p.flow_gain, in.has_pressures, in.pa_pa, in.pb_pa, in.dt_s);
    const bool demand_at_rest = in.y_d_dot_m_s == Real(0) && in.y_d_ddot_m_s2 == Real(0);
    since_profile_s_ = demand_at_rest ? since_profile_s_ + in.dt_s : Real(0);
    // After the profile, near enough the target for the end-game's parts to act.
    const bool near_target_at_rest =
        p.endgame.enabled && demand_at_rest && std::fabs(e_reading_m) <= p.endgame.near_band_m;
    // The line aims past the target until the piston gets there (smc_aim.hpp).
    aim_.update(p.aim, in.y_d_dot_m_s, demand_at_rest, e_reading_m, x.v_m_s,
                p.endgame.rest_speed_m_s, in.dt_s);
    const Real e = in.y_d_m - x.y_m + aim_.offset_m(p.aim, p.endgame.count_m);
    const Real e_dot = in.y_d_dot_m_s - v_line_m_s;
    const Real e_ddot = in.y_d_ddot_m_s2 - x.a_m_s2;
    const Real j_d = in.dt_s > Real(0) ? (in.y_d_ddot_m_s2 - a_d_prev_) / in.dt_s : Real(0);
    a_d_prev_ = in.y_d_ddot_m_s2;

    // The model with the valve the profile shows (smc_observed_valve.hpp; off: as told).
    const PneumaticAxisModel<Real> model = observed_valve_.model(p.observed_valve, p.model);
    const ScheduledGains<Real> g = scheduled_gains(p.schedule, model, x.y_m);
    // The line's speed is bounded by the approach speed and by the speed from which the
    // axis can still stop on the target (smc_braking.hpp).
    const Real v_stop = stopping_speed_m_s(p.braking, p.model, e, g.natural_frequency_rad_s);
    const Real v_bound = v_stop < p.approach_speed_m_s ? v_stop : p.approach_speed_m_s;
    sig_.bandwidth_factor = ring_guard_.factor();
    const Real bandwidth_rad_s = p.reaching_bandwidth_rad_s * sig_.bandwidth_factor *
                                 observed_valve_.bandwidth_factor(p.observed_valve);
    // The speed loop's gain rolled off at a stiff air spring (smc_schedule.hpp); the line's
    // slope rises by the same factor, so that the position gain k_s lambda stays.
    const Real rolloff = rolloff_factor(p.schedule, g.natural_frequency_rad_s);
    const Real k_s =
        rolloff * bounded_reaching_gain(p.reaching_gain, g.natural_frequency_rad_s, bandwidth_rad_s,
                                        p.reaching_bandwidth_conductance,
                                        model.valve_conductance_m3_per_s_pa);
    const Real lambda_per_s = g.lambda_per_s / rolloff;
    sig_.lambda_per_s = lambda_per_s;
    Real approach = clamp(lambda_per_s * e, -v_bound, v_bound);
    // After the profile, at least the crawl speed towards the target (smc_crawl.hpp).
    const Real crawl_m_s = demand_at_rest
                               ? sign(e) * crawl_speed_m_s(p.crawl, p.model, e, p.endgame.count_m)
                               : Real(0);
    if (std::fabs(crawl_m_s) > std::fabs(approach)) approach = crawl_m_s;
    sig_.s_m_s = e_dot + approach;
    // Friction feed-forward: the seal friction must be built up as a pressure force before
    // the piston follows the demand (F_c tanh(v_d/v_s)); its rate is a command.
    const Real th = std::tanh(in.y_d_dot_m_s / p.friction_speed_m_s);
    const Real friction_rate_n_s =
        p.model.friction_n * (Real(1) - th * th) * in.y_d_ddot_m_s2 / p.friction_speed_m_s;
    sig_.u_ff = p.feedforward ? in.y_d_dot_m_s * g.u_per_m_s + j_d * g.u_per_m_s3 +
                                    friction_rate_n_s * g.u_per_n_s
                              : Real(0);
    sig_.u_smc = k_s * sig_.s_m_s * g.u_per_m_s + rolloff * g.u_per_m_s2 * e_ddot;
    // What the reaching bandwidth leaves of the speed loop's gain (bound of the learned gain).
    const Real loop_rad_s = k_s * g.natural_frequency_rad_s;
    const Real loop_headroom = bandwidth_rad_s > Real(0) && loop_rad_s > Real(0)
                                   ? bandwidth_rad_s / loop_rad_s
                                   : p.flow_gain.max_ratio;

    // The pause from the last tick's hold state: it freezes the creep before it is updated.
    const bool creeping = near_target_at_rest && !endgame_.holding();
    creep_pause_.update(p.creep_pause, creeping, e_reading_m, x.v_m_s, p.endgame.count_m, in.dt_s);
    sig_.creep_pause = creep_pause_.pausing();
    // A crawling piston is caught where friction stops it (smc_crawl.hpp).
    EndgameParams<Real> endgame = p.endgame;
    endgame.stop_lead_s = crawl_stop_lead_s(p.crawl, p.model, x.v_m_s, p.endgame.stop_lead_s);
    endgame_.update(endgame, demand_at_rest, e_reading_m, x.v_m_s, in.dt_s, creep_pause_.pausing());
    // The creep scaled to the model valve's force rate (smc_creep_schedule.hpp); the
    // breakaway brake acts on the speed above the crawl's.
    const Real creep =
        endgame_.creep() * creep_gain(p.creep_schedule, g.u_per_n_s) *
        count_creep_factor(p.count_creep, e_reading_m, p.endgame.count_m, since_profile_s_);
    sig_.creep = creep - (endgame_.braking() ? rolloff * p.endgame.breakaway_brake_gain *
                                                   (x.v_m_s - crawl_m_s) * g.u_per_m_s
                                             : Real(0));
    sig_.holding = endgame_.holding();
    // The model's force rate per unit command, N/s (0 without a model), for the stuck build
    // and the breakaway pulse.
    const Real force_rate_n_s = g.u_per_n_s > Real(0) ? Real(1) / g.u_per_n_s : Real(0);
    // The declared load only where the build reads it (a sine on the 2 ms path otherwise).
    const bool build_active = near_target_at_rest && !sig_.holding;
    const Real build_load_n = p.stuck_build.enabled && build_active && in.has_pressures
                                  ? load_force_n(p.model, p.load, x.y_m)
                                  : Real(0);
    stuck_build_.update(p.stuck_build, build_active, p.model, e_reading_m, x.v_m_s,
                        p.endgame.rest_speed_m_s, p.endgame.count_m, force_rate_n_s,
                        in.has_pressures, in.pa_pa, in.pb_pa, build_load_n, in.dt_s);
    sig_.creep += stuck_build_.command();
    learn_v_m_s_ = x.v_m_s;
    learn_y_m_ = x.y_m;
    learn_a_m_s2_ = x.a_m_s2;
    learn_kv_m_s_ = g.u_per_m_s > Real(0) ? Real(1) / g.u_per_m_s : Real(0);
    learn_sliding_ = !sig_.holding && std::fabs(e) > p.endgame.near_band_m;
    const bool away = e * x.v_m_s < Real(0) && std::fabs(x.v_m_s) > p.endgame.rest_speed_m_s &&
                      std::fabs(e) > p.endgame.count_m;
    // Bounded as the line's gain is (reaching_bandwidth): a light axis near its cap end
    // rings at w_n and runs away under the full gain (up to 29 mm on product.toml).
    const Real overrun_gain =
        p.reaching_gain > Real(0) ? p.overrun_brake_gain * k_s / p.reaching_gain : Real(0);
    if (overrun_gain > Real(0) && away && !sig_.holding && !endgame_.braking())
      sig_.creep -= overrun_gain * x.v_m_s * g.u_per_m_s;
    // A piston that rested near the target and breaks away gets one reverse pulse, through
    // the hold too: the hold would close the valve as the lurch passes the target.
    BreakawayPulseParams<Real> pulse = p.breakaway_pulse;
    pulse.trigger_speed_m_s = breakaway_trigger_speed(pulse, p.endgame.count_m, in.dt_s);
    breakaway_pulse_.update(
        pulse,
        breakaway_pulse_active(p.breakaway_pulse, near_target_at_rest, p.endgame.enabled,
                               in.y_d_dot_m_s, e_reading_m, p.endgame.near_band_m),
        e_reading_m,
        first_counts_speed(p.lurch_first_counts, x.v_m_s, reading_step_m, e_before_m,
                           p.endgame.count_m, in.dt_s),
        p.endgame.rest_speed_m_s, force_rate_n_s, p.model.friction_n, in.dt_s);
    sig_.breakaway_pulse = breakaway_pulse_.pulsing();
    const Real overlap = p.overlap_scale * p.model.valve_overlap;
    if (sig_.breakaway_pulse) {
      return track(beyond_overlap(breakaway_pulse_.command(p.breakaway_pulse), overlap), x.v_m_s,
                   in.dt_s);
    }
    if (fine_step(p, demand_at_rest, e_reading_m, x.v_m_s, in.dt_s)) {
      // The pulses replace the creep; a piston that moves between them (it broke away) is
      // braked by the line and the breakaway brake as before.
      sig_.creep -= creep;
      const bool moving = std::fabs(x.v_m_s) > p.endgame.rest_speed_m_s;
      if (fine_.pulsing() || !moving) {
        return track(beyond_overlap(fine_.command(), p.model.valve_overlap), x.v_m_s, in.dt_s);
      }
    }
    if (sig_.holding) {
      const bool moving = std::fabs(x.v_m_s) > brake_speed_m_s(p.endgame, in.dt_s);
      if (p.hold_brake_gain > Real(0) && moving) {
        const Real u = with_flow_gain(-p.hold_brake_gain * x.v_m_s * g.u_per_m_s, x.y_m, Real(0),
                                      loop_headroom);
        return valve_command(dead_zone_compensate(u, overlap, p.overlap_band), p.u_max);
      }
      return hold_command(in.dt_s, e_reading_m / p.endgame.count_m, !moving, g.u_per_n_s);
    }

    if (sig_.creep_pause) return track(Real(0), x.v_m_s, in.dt_s);
    // The end-game's creep and brakes keep the learned gain of every sample (a speed of 0):
    // the free-sliding gain is the line's (learned_gain.free_speed).
    const Real u = with_flow_gain(sig_.u_ff + sig_.u_smc + sig_.creep, x.y_m,
                                  near_target_at_rest ? Real(0) : x.v_m_s, loop_headroom);
    // The end-game's hunt near the target (creep, lurch, brake) is no ring of the loop: on
    // the high-friction axes it swings the command as widely, and their stiffness is what
    // frees them (smc_ring_guard.hpp).
    line_command_ = !near_target_at_rest;
    return track(valve_command(dead_zone_compensate(u, overlap, p.overlap_band), p.u_max), x.v_m_s,
                 in.dt_s);
  }

  // The hold: the valve at its closed centre, after the relief has taken back the force
  // built up at rest (smc_hold_relief.hpp), but for the trim's force rate while the reading
  // is off the target's count (smc_hold_trim.hpp). e_counts: the reading's error in counts;
  // at_rest from the speed estimate; u_per_n_s: the command per force rate at the piston
  // (1/K_q).
  Real hold_command(Real dt_s, Real e_counts, bool at_rest, Real u_per_n_s) {
    if (!was_holding_) {
      relief_.start(params_.relief);
      hold_trim_.reset();
    }
    was_holding_ = true;
    const Real r = relief_.command(params_.relief, dt_s);
    sig_.relieving = r != Real(0);
    if (sig_.relieving) return beyond_overlap(r, params_.model.valve_overlap);
    const Real trim_n_s =
        hold_trim_.rate_n_s(params_.hold_trim, e_counts, params_.endgame.hold_enter_counts,
                            params_.endgame.hold_exit_counts, at_rest, dt_s);
    if (trim_n_s == Real(0)) return Real(0);
    return beyond_overlap(trim_n_s * u_per_n_s, params_.model.valve_overlap);
  }

  // A command beyond the spool's overlap (a pulse, the relief) with the overlap added in its
  // direction, so that it acts on the chambers as given.
  Real beyond_overlap(Real u, Real overlap) const {
    return valve_command(u + overlap * sign(u), params_.u_max);
  }

  // The command for the nominal axis, rescaled to the speed the valve gives in its
  // direction at the measured chamber pressures (smc_flow_gain.hpp; 1 without them).
  Real with_flow_gain(Real u, Real y_m, Real v_m_s, Real loop_headroom) {
    const bool measured = params_.flow_gain.enabled && pressures_.valid();
    if (measured) {
      sig_.flow_scale = flow_gain_scale(params_.flow_gain, params_.model, y_m, true,
                                        pressures_.pa_pa(), pressures_.pb_pa(), u);
      return u * sig_.flow_scale;
    }
    // Without pressures: predicted from the declared load (smc_load_pressures.hpp), which
    // replaces the learned gain or has it learn what is left.
    const LoadPressuresParams<Real>& lp = params_.load_flow_gain;
    const bool predicted = lp.enabled && load_declared(params_.load);
    const Real learned = predicted && !lp.learned_on_top
                             ? Real(1)
                             : learner_.scale(params_.learned_gain, u, loop_headroom, v_m_s);
    const Real bound = params_.flow_gain.max_ratio;
    sig_.flow_scale = clamp(load_scale(y_m, u, loop_headroom) * learned, Real(1) / bound, bound);
    return u * sig_.flow_scale;
  }

  // The flow gain's factor on u predicted from the declared load (1 without one).
  Real load_scale(Real y_m, Real u, Real loop_headroom = Real(1e6)) const {
    return load_flow_gain_scale(params_.load_flow_gain, params_.load, params_.model,
                                params_.flow_gain.max_ratio, y_m, u, loop_headroom);
  }

  // Outside the hold every command sent is counted by the relief while the piston rests.
  Real track(Real u_out, Real v_m_s, Real dt_s) {
    was_holding_ = false;
    sig_.relieving = false;
    relief_.track(u_out, params_.model.valve_overlap,
                  std::fabs(v_m_s) <= params_.endgame.rest_speed_m_s, dt_s);
    return u_out;
  }

  // The fine positioning (smc_fine_pulse.hpp) takes over once the piston has come to rest
  // within near_band after the profile, and keeps the valve until the demand moves or the
  // error leaves the band; the hold still wins on the count. True: it owns the valve.
  bool fine_step(const Params& p, bool demand_at_rest, Real e_m, Real v_m_s, Real dt_s) {
    const Real band_m = p.fine.band_counts * p.endgame.count_m;
    const bool in_band =
        std::fabs(e_m) <= (band_m < p.endgame.near_band_m ? band_m : p.endgame.near_band_m);
    if (!p.fine.enabled || !p.endgame.enabled || !demand_at_rest || !in_band) {
      fine_engaged_ = false;
      fine_.stop();
    } else if (std::fabs(v_m_s) <= p.endgame.rest_speed_m_s) {
      fine_engaged_ = true;
    }
    if (fine_engaged_ && endgame_.holding()) fine_.stop();
    sig_.fine = fine_engaged_ && !endgame_.holding();
    if (sig_.fine)
      fine_.update(p.fine, e_m, v_m_s, p.endgame.count_m, p.endgame.rest_speed_m_s, dt_s);
    return sig_.fine;
  }

  Params params_{};
  estimation::AlphaBetaGamma<Real> filter_{};
  estimation::AdaptiveWindowSpeed<Real> speed_window_{};
  Endgame<Real> endgame_{};
  FinePulse<Real> fine_{};
  HoldRelief<Real> relief_{};
  HoldTrim<Real> hold_trim_{};
  AimPast<Real> aim_{};
  FlowGainPressures<Real> pressures_{};
  SpeedGainLearner<Real> learner_{};
  BreakawayPulse<Real> breakaway_pulse_{};
  CreepPause<Real> creep_pause_{};
  RingGuard<Real> ring_guard_{};
  DemandWarp<Real> demand_warp_{};
  ObservedValve<Real> observed_valve_{};
  StuckBuild<Real> stuck_build_{};
  bool line_command_ = false;  // this tick's command is the line's (the ring guard counts it)
  Real learn_v_m_s_ = 0;
  Real learn_a_m_s2_ = 0;
  Real learn_kv_m_s_ = 0;
  Real learn_y_m_ = 0;
  bool learn_sliding_ = false;
  bool fine_engaged_ = false;
  bool was_holding_ = false;
  ProductSmcSignals<Real> sig_{};
  Real a_d_prev_ = 0;
  Real last_reading_m_ = 0;    // the reading the last tick (smc_lurch.hpp)
  Real last_e_reading_m_ = 0;  // the error from it
  Real since_profile_s_ = 0;   // time since the profile ended (smc_lurch.hpp's count creep)
  bool primed_ = false;
};

}  // namespace servopneu::fw::control
