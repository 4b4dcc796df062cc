#pragma once
// End-game of the product sliding mode law: how the last counts are reached and held.
// Near the target a closed-centre valve with overlap parks the piston a few counts off:
// the small command the surface asks for there lies inside the overlap, no air flows, and
// static friction holds the piston. Two parts remove that:
// - creep: once the demand is at rest and the error is within near_band, a command that
//   grows at creep_rate towards the target (beyond the overlap compensation) builds the
//   force slowly until the piston breaks away, so it breaks away with the least excess
//   force (the least lurch); it stops growing while the piston already moves towards the
//   target and restarts from 0 when the error changes sign;
// - hold: on the target count (|e| <= hold_enter), or within one count and at rest for
//   accept_time, the valve goes to its closed centre and stays there until the reading
//   leaves hold_exit: the trapped air and friction hold the piston, and nothing hunts
//   around the count.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct EndgameParams {
  bool enabled = true;
  Real count_m = Real(10e-6);  // the position sensor's count (the unit's sensor)
  // Where the piston lies within the count the reading shows, in counts above the
  // reading: an incremental encoder counts floor(x/count), so the piston is anywhere in
  // [reading, reading + 1 count) and best taken at its middle (0.5); an absolute encoder
  // that rounds has its reading in the middle already (0). Without it the law holds one
  // count above the target as "on the count" while the piston is up to two counts off.
  Real reading_offset_counts = Real(0.5);
  Real hold_enter_counts = Real(0.5);
  Real hold_exit_counts = Real(1.2);
  // Hold only once the reading has crossed the target: with reading_offset 0.5 the readings
  // one below the target and the target itself are both within hold_enter (|e| = 0.5), and
  // the first one an approach reaches leaves the piston just inside the far edge of the
  // one-count window (from below at target - 1 count + the overlap, from above at target +
  // 1 count - that), where a micrometre of drift in the hold takes it out. The crossing
  // between the two readings is the target itself: held just past it the piston is
  // within a fraction of a count. The side an approach comes from is that of the last
  // error outside hold_enter (at the end-game's start, its error). 0: hold on either.
  bool hold_on_crossing = false;
  // After the hold was left by one count's step of the reading across an edge that lies on
  // the settling band's boundary (an incremental encoder's hold readings are the target's
  // and the one below it, with the piston anywhere in the two counts: the edges one count
  // either side are exactly one count off), the hold is entered again only on a reading whose
  // count does not touch that edge: for the incremental encoder the one across the target.
  // Why (docs/product-law-log.md, "The count's edge"): a piston parked on such an edge flickers
  // between the two readings (a micrometre of drift in the hold, or none: a start on a whole
  // count), the hold leaves on the outer one and is entered again on the inner one a tick
  // later, and the move ends exactly one count off, outside the band, for the rest of the
  // run. Cleared once the hold is entered. On by default since 2026-12-24 (full grids pass
  // 89.1 -> 90.1 % without pressure sensors, 89.8 -> 90.3 % with them; it costs the hold's
  // peak-to-peak on the moves it brings across the target, docs/product-law-log.md, "The count's
  // edge"). 0: the hold readings as before.
  bool edge_cross = true;
  // How long the edge keeps the hold off its neighbour reading, s (0: until the hold is
  // entered clear of it): a piston stuck with its seal loaded towards the target needs a
  // breakaway to cross, and after this the hold takes the inner reading as before.
  Real edge_cross_time_s = Real(0);
  // While it crosses from the edge's neighbour reading, no breakaway brake: the count's step
  // in the speed estimate as the reading leaves the edge (5 mm/s with the 0.01 mm encoder)
  // made the brake push the piston back onto it, a relay across the edge to the run's end.
  bool edge_cross_unbraked = true;
  Real accept_counts = Real(1);       // within this and at rest for accept_time: hold too
  Real accept_time_s = Real(50);      // off: one count off never counts as settled
  Real rest_speed_m_s = Real(0.002);  // |v| below: at rest
  Real near_band_m = Real(0.001);     // creep only within this error
  Real creep_rate_per_s = Real(0.05);
  Real creep_max = Real(0.03);
  Real stop_lead_s =
      Real(0.02);  // hold when the reading, run on at this speed for this long, is on the count
  // Breakaway brake: within near_band after the profile, a piston moving faster than
  // brake_speed has broken away (stick-slip): the force stored to free it (static above
  // Coulomb friction) still acts and would carry it past the target. The law then adds
  // this many times its speed feedback (-v/K_v) on top of the sliding line's own, so the
  // stored air is let out while the lurch is still short. 0: off.
  Real breakaway_brake_gain = Real(6);
  // Above this speed the end-game's brakes act: the breakaway brake outside the hold and the
  // hold brake in it (product_smc.hpp; below it the piston rests in the hold and its trim may
  // act), with a sensor whose count in a tick is faster than rest_speed (brake_speed_m_s()
  // below; with a finer one they act above rest_speed). Lower than rest_speed: a brake that lets go
  // at 2 mm/s leaves the tail of a lurch, and of each count's step in the filter's speed, unbraked,
  // and the piston runs on past the target. 1.5 mm/s against 2 on the full grids: overshoot <= 0.1
  // mm 85.3 -> 92.0 %, moves above 0.5 mm 32 -> 23, pass 92.0 -> 93.2 % (docs/product-law-log.md,
  // "The brakes' own speed"); lower still, the brake fights the creep the 1 um transducer resolves.
  Real brake_speed_m_s = Real(0.0015);
  // A reading that steps back to the count it left less than this long ago is the piston
  // dithering on a count's edge, not moving: the creep keeps the force it has built instead
  // of being taken back as for a breakaway towards the target. Without it a piston parked on
  // an edge a few counts off had its creep reset at every step of the reading towards the
  // target and never built the force to leave (an M5 valve: 2-5 counts off, the command
  // reversing 100 times a second). With a sensor whose count in a tick outruns the rest speed
  // only (reading_toggles() below). 0.05 s against 0 on the full grids: pass 93.5 -> 94.3 %,
  // hold <= 1 count 97.8 -> 98.7 %, the M5 valve's grid 82.1 -> 86.3 %, but the perturbed
  // twins 86.6 -> 85.0 % (docs/product-law-log.md, "The count's toggle"). 0: off.
  Real toggle_time_s = Real(0.05);
};

template <typename Real>
constexpr bool valid(const EndgameParams<Real>& p) {
  return p.count_m > Real(0) && p.count_m < Real(0.01) && p.reading_offset_counts >= Real(0) &&
         p.reading_offset_counts < Real(1) && p.hold_enter_counts >= Real(0) &&
         p.hold_enter_counts <= p.accept_counts && p.accept_counts < p.hold_exit_counts &&
         p.hold_exit_counts < Real(1e4) && p.accept_time_s >= Real(0) &&
         p.accept_time_s < Real(100) && p.rest_speed_m_s >= Real(0) &&
         p.rest_speed_m_s < Real(10) && p.near_band_m >= Real(0) && p.near_band_m < Real(10) &&
         p.creep_rate_per_s >= Real(0) && p.creep_rate_per_s < Real(1e3) &&
         p.creep_max >= Real(0) && p.creep_max <= Real(1) && p.stop_lead_s >= Real(0) &&
         p.stop_lead_s < Real(1) && p.breakaway_brake_gain >= Real(0) &&
         p.breakaway_brake_gain < Real(1e3) && p.brake_speed_m_s >= Real(0) &&
         p.brake_speed_m_s < Real(10) && p.edge_cross_time_s >= Real(0) &&
         p.edge_cross_time_s < Real(100) && p.toggle_time_s >= Real(0) &&
         p.toggle_time_s < Real(10);
}

// Whether one count of the sensor in a tick (dt_s) is faster than the rest speed: the
// 0.01 mm encoder (5 mm/s), not a 1 um transducer (0.5 mm/s) or a finer one.
template <typename Real>
constexpr bool count_outruns_rest_speed(const EndgameParams<Real>& p, Real dt_s) {
  return dt_s > Real(0) && p.count_m / dt_s > p.rest_speed_m_s;
}

// The speed the brakes act above this tick (dt_s): brake_speed where one count in a tick is
// faster than the rest speed (the 0.01 mm encoder: 5 mm/s), whose count steps the state
// filter reads as bursts the brakes must catch the tails of; the rest speed with a finer
// sensor (1 um: 0.5 mm/s), whose filtered speed shows the pre-sliding creep itself, which a
// lower speed would only brake. On each sensor's own grids the lower speed gained only with
// the 0.01 mm encoder (docs/product-law-log.md, "The brakes' own speed").
template <typename Real>
constexpr Real brake_speed_m_s(const EndgameParams<Real>& p, Real dt_s) {
  return count_outruns_rest_speed(p, dt_s) ? p.brake_speed_m_s : p.rest_speed_m_s;
}

// Whether a step of the reading from e_before_m (a hold reading: within hold_enter_counts)
// to e_after_m (errors from the reading's middle) crosses a count edge on the settling band's
// boundary: one count's step, the edge between the two readings at least kEdgeCounts from the
// target. The edge's error is returned in counts through edge_counts (0 when it is not such a
// step). With the absolute transducer (rounding, offset 0) the hold reading is the target's
// own and its edges lie half a count off: never such a step.
template <typename Real>
constexpr bool band_edge_step(Real e_before_m, Real e_after_m, Real count_m, Real hold_enter_counts,
                              Real& edge_counts) {
  constexpr Real kEdgeCounts = Real(0.75);  // an edge this far off lies on the band's boundary
  constexpr Real kRounding = Real(0.01);    // counts: float rounding of the reading's middle
  edge_counts = Real(0);
  if (!(count_m > Real(0))) return false;
  const Real before = e_before_m / count_m;
  const Real after = e_after_m / count_m;
  const Real step = magnitude(after - before);
  const Real edge = (before + after) / Real(2);
  if (magnitude(before) > hold_enter_counts + kRounding || step < Real(0.5) || step > Real(1.5) ||
      magnitude(edge) < kEdgeCounts)
    return false;
  edge_counts = edge;
  return true;
}

template <typename Real = float>
class Endgame {
 public:
  void reset() {
    holding_ = false;
    creep_ = 0;
    rest_s_ = 0;
    braking_ = false;
    side_ = 0;
    started_ = false;
    edge_counts_ = 0;
    edge_s_ = 0;
    last_e_m_ = 0;
    before_step_e_m_ = 0;
    since_step_s_ = Real(1e9);
  }

  // demand_at_rest: the profile has ended. e_m from the reading, v_m_s the speed estimate.
  // creep_frozen: the creep keeps its value this tick (smc_creep_pause.hpp).
  void update(const EndgameParams<Real>& p, bool demand_at_rest, Real e_m, Real v_m_s, Real dt_s,
              bool creep_frozen = false) {
    if (!p.enabled || !demand_at_rest) {
      reset();
      return;
    }
    const Real abs_e_counts = std::fabs(e_m) / p.count_m;
    const bool at_rest = std::fabs(v_m_s) <= p.rest_speed_m_s;
    rest_s_ = at_rest && abs_e_counts <= p.accept_counts ? rest_s_ + dt_s : Real(0);
    // The side the piston comes from (hold_on_crossing).
    if (!started_ || abs_e_counts > p.hold_enter_counts) side_ = sign(e_m);
    started_ = true;
    if (holding_) {
      if (abs_e_counts > p.hold_exit_counts) {
        holding_ = false;
        // Left across an edge on the band's boundary: the piston sits on it (edge_cross).
        Real edge = 0;
        if (p.edge_cross && band_edge_step(last_e_m_, e_m, p.count_m, p.hold_enter_counts, edge)) {
          edge_counts_ = edge;
          edge_s_ = 0;
        }
      }
    } else {
      // A piston still running towards the target is caught where it will stop.
      const Real lead_e = e_m - v_m_s * p.stop_lead_s;
      const bool crossed = !p.hold_on_crossing || side_ == Real(0) || sign(e_m) != side_;
      // Within hold_enter the prediction does not stand for the crossing (a count's step
      // makes the speed estimate jump, and with it the predicted stop).
      const bool lead_crossed =
          crossed || (abs_e_counts > p.hold_enter_counts && sign(lead_e) != side_);
      const bool will_stop_on_count =
          lead_crossed && (std::fabs(lead_e) / p.count_m <= p.hold_enter_counts ||
                           (lead_e * e_m < Real(0) && abs_e_counts <= p.accept_counts));
      // After leaving across the band's edge, not on a reading whose count touches it (for
      // edge_cross_time at most).
      edge_s_ += dt_s;
      if (p.edge_cross_time_s > Real(0) && edge_s_ > p.edge_cross_time_s) edge_counts_ = 0;
      const Real from_edge_counts = e_m / p.count_m - edge_counts_;
      const bool clear_of_edge =
          edge_counts_ == Real(0) || magnitude(from_edge_counts) > Real(0.51);
      if (clear_of_edge && ((crossed && abs_e_counts <= p.hold_enter_counts) ||
                            will_stop_on_count || rest_s_ >= p.accept_time_s)) {
        holding_ = true;
        edge_counts_ = 0;
      }
    }
    const bool toggle = reading_toggles(p, e_m, dt_s);
    last_e_m_ = e_m;
    braking_ = false;
    if (holding_ || std::fabs(e_m) > p.near_band_m) {
      creep_ = 0;
      return;
    }
    // Crossing from the edge's neighbour reading (edge_cross_unbraked).
    const bool crossing_edge = p.edge_cross_unbraked && edge_counts_ != Real(0) &&
                               abs_e_counts <= p.hold_enter_counts + Real(0.01);
    braking_ = p.breakaway_brake_gain > Real(0) && std::fabs(v_m_s) > brake_speed_m_s(p, dt_s) &&
               !crossing_edge;
    const Real direction = sign(e_m);
    if (creep_ * direction < Real(0)) creep_ = 0;  // the error changed sign
    if (creep_frozen) return;
    // Once the piston breaks away, the force that freed it is taken back at once: what
    // is left of it would carry the piston on past the target (the stick-slip lurch).
    const bool moving_towards = v_m_s * direction > p.rest_speed_m_s && !toggle;
    creep_ = moving_towards ? Real(0) : creep_ + direction * p.creep_rate_per_s * dt_s;
    creep_ = clamp(creep_, -p.creep_max, p.creep_max);
  }

  bool holding() const { return holding_; }
  Real creep() const { return creep_; }
  // The breakaway brake acts this tick (see EndgameParams::breakaway_brake_gain).
  bool braking() const { return braking_; }

 private:
  // Whether the reading (e_m) steps this tick back to the count it left within toggle_time,
  // with a sensor whose count in a tick outruns the rest speed (the 0.01 mm encoder, whose
  // edge dithering reads as 5 mm/s bursts; a 1 um transducer's dithering is the creep itself,
  // and its grids lost with the toggle: within 2 um 92.9 -> 92.7 %).
  bool reading_toggles(const EndgameParams<Real>& p, Real e_m, Real dt_s) {
    if (e_m == last_e_m_) {
      since_step_s_ += dt_s;
      return false;
    }
    const bool back = p.toggle_time_s > Real(0) && count_outruns_rest_speed(p, dt_s) &&
                      since_step_s_ < p.toggle_time_s &&
                      std::fabs(e_m - before_step_e_m_) < Real(0.5) * p.count_m;
    before_step_e_m_ = last_e_m_;
    since_step_s_ = 0;
    return back;
  }

  bool holding_ = false;
  Real creep_ = 0;
  Real rest_s_ = 0;
  bool braking_ = false;
  Real side_ = 0;  // sign of the error the piston comes from (hold_on_crossing)
  bool started_ = false;
  Real edge_counts_ = 0;           // the band edge the hold was left across, counts (0: none)
  Real edge_s_ = 0;                // time since the hold was left across it
  Real last_e_m_ = 0;              // the error the last tick (the step across an edge)
  Real before_step_e_m_ = 0;       // the error before the reading's last step
  Real since_step_s_ = Real(1e9);  // time since the reading's last step
};

}  // namespace servopneu::fw::control
