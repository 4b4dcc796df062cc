#pragma once
// The end-game's fast force build while the piston is stuck short of the target (product
// law, product_smc.hpp). After the profile the end-game's creep (smc_endgame.hpp) builds
// the force that frees a piston stuck a few counts off slowly, so that the seal lets go with
// the least excess force; but it builds it from wherever the profile left it, through the
// whole band below the breakaway. On a high-friction axis with a small valve that took
// 0.6 s (100 N/s from 25 N to the 61 N static friction of a dgpl25 on an M5 valve), and back
// from a lurch past, the force swung through the whole static band, 0.9 s: the move ended
// stuck (docs/commissioning.md, "2026-12-24: static identification beyond the presliding; what the
// law does with the friction").
//
// The axis model's static friction (breakaway, axis_model.static_friction) tells how far
// the force can be raised without freeing the piston. While the piston rests short of the
// target, this part adds a command beyond the overlap that builds the force towards the
// target at rate_per_s times the static friction per second, up to margin times it; the
// creep then goes on slowly through the rest of the band, and the build is cut once the
// piston breaks away (faster than the rest speed). The force the piston rests with:
// - with pressure sensors, the pressure force (pressure_force_n()) and the declared load
//   (load_force_n()): what holds the piston is friction, so it is what needs building;
// - without them, rest_force_fraction times the Coulomb friction in the direction the
//   piston last moved (a piston stops when the force falls below the sliding friction),
//   plus what this part's command has built at the model's force rate K_q since.
#include <cmath>

#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct StuckBuildParams {
  // On by default since 2026-12-25 (docs/product-law-log.md, "The stuck build on, by valve
  // size"): with the brakes' own speed it passes more moves on every valve size the unit is
  // commissioned for (the product grid on an M5 valve 77.1 -> 82.1 %, on the 1/8-HF 93.5 ->
  // 93.7 %) and more of the perturbed twins (86.1 -> 86.6 %).
  bool enabled = true;
  Real margin = Real(0.7);       // build fast up to this fraction of the static friction, -
  Real rate_per_s = Real(5);     // fast build's force rate, static friction per second
  Real max_command = Real(0.3);  // bound of the build's command beyond the overlap, -
  // At rest this long (after the profile, or after a breakaway) before a build starts: the
  // piston that just stopped settles its presliding first.
  Real rest_time_s = Real(0.03);
  // Without pressure sensors: the force the piston rests with, as a fraction of the Coulomb
  // friction in the direction it last moved.
  Real rest_force_fraction = Real(1);
  Real filter_s = Real(0.01);  // low-pass of the pressure force, s
  // Breakaway: the piston slides faster than the rest speed and has left the point it
  // rested at by more than this, counts. Below it a count's drift in the presliding (the
  // speed estimate's step at the count) pauses the build but keeps what it built.
  Real breakaway_counts = Real(2);
  // Stuck: besides resting below the rest speed, no progress of this much towards the target
  // for rest_time. A piston that slides slowly on (below the rest speed, the friction near its
  // Coulomb level) is not stuck: a fast build there lurched it past the target, and back, to
  // the run's end (dsnu25 30 -> 20 mm with the absolute encoder). 0: by the speed alone.
  Real progress_m = Real(10e-6);
  // No fast build within this error of the target: the last counts of a fine sensor (1 um
  // absolute transducer, fine encoder) are the creep's, which frees the piston with the least
  // excess force; a build to the margin lurched it by more than they allow.
  Real min_error_m = Real(20e-6);
};

template <typename Real>
constexpr bool valid(const StuckBuildParams<Real>& p) {
  return p.margin >= Real(0) && p.margin <= Real(1) && p.rate_per_s >= Real(0) &&
         p.rate_per_s < Real(1e3) && p.max_command >= Real(0) && p.max_command <= Real(1) &&
         p.rest_time_s >= Real(0) && p.rest_time_s < Real(10) &&
         p.rest_force_fraction >= Real(-1) && p.rest_force_fraction <= Real(1) &&
         p.filter_s >= Real(0) && p.filter_s < Real(10) && p.breakaway_counts >= Real(0) &&
         p.breakaway_counts < Real(1e4) && p.progress_m >= Real(0) && p.progress_m < Real(1) &&
         p.min_error_m >= Real(0) && p.min_error_m < Real(1);
}

template <typename Real = float>
class StuckBuild {
 public:
  void reset() {
    direction_ = 0;
    last_motion_ = 0;
    rest_s_ = 0;
    rest_e_m_ = 0;
    progress_e_m_ = 0;
    built_n_ = 0;
    done_ = false;
    primed_ = false;
    command_ = 0;
  }

  // One tick. active: the end-game creeps (after the profile, within near_band, not
  // holding). e_m the error from the reading, v_m_s the speed estimate, count_m the sensor's
  // count; force_rate_n_s the
  // model's K_q per unit command at the piston; has_pressures with pa_pa, pb_pa the raw
  // chamber readings; load_n the declared load's force along +x at the piston.
  void update(const StuckBuildParams<Real>& p, bool active, const PneumaticAxisModel<Real>& m,
              Real e_m, Real v_m_s, Real rest_speed_m_s, Real count_m, Real force_rate_n_s,
              bool has_pressures, Real pa_pa, Real pb_pa, Real load_n, Real dt_s) {
    command_ = 0;
    const bool moving = std::fabs(v_m_s) > rest_speed_m_s;
    if (moving) last_motion_ = sign(v_m_s);
    if (!p.enabled || !active || !(m.static_friction_n > Real(0)) || !(force_rate_n_s > Real(0)) ||
        !std::isfinite(e_m) || !std::isfinite(v_m_s)) {
      direction_ = 0;
      rest_s_ = 0;
      primed_ = false;
      return;
    }
    // Pressure force plus load: what friction holds the piston against, low-passed.
    const bool measured =
        has_pressures && std::isfinite(pa_pa) && std::isfinite(pb_pa) && std::isfinite(load_n);
    if (measured) {
      const Real drive_n = pressure_force_n(m, pa_pa, pb_pa) + load_n;
      drive_n_ = primed_ ? lowpass_step(drive_n_, drive_n, dt_s, p.filter_s) : drive_n;
      primed_ = true;
    } else {
      primed_ = false;
    }
    const Real direction = sign(e_m);
    if (direction != direction_) {
      // A new approach (or the piston crossed the target): a new rest state.
      direction_ = direction;
      rest_e_m_ = e_m;
      progress_e_m_ = std::fabs(e_m);
      rest_s_ = 0;
      built_n_ = 0;
      done_ = false;
    }
    if (moving) {
      rest_s_ = 0;
      if (std::fabs(e_m - rest_e_m_) > p.breakaway_counts * count_m) {
        // It broke away: the build is cut, and the force it rests with next is a new one.
        rest_e_m_ = e_m;
        built_n_ = 0;
        done_ = false;
      }
      return;
    }
    if (p.progress_m > Real(0) && std::fabs(e_m) <= progress_e_m_ - p.progress_m) {
      progress_e_m_ = std::fabs(e_m);  // it still creeps towards the target: not stuck
      rest_s_ = 0;
      return;
    }
    rest_s_ += dt_s;
    if (done_ || rest_s_ < p.rest_time_s || std::fabs(e_m) < p.min_error_m) return;
    const Real rest_n = last_motion_ * direction * p.rest_force_fraction * m.friction_n;
    const Real towards_n = measured ? direction * drive_n_ : rest_n + built_n_;
    if (towards_n >= p.margin * m.static_friction_n) {
      done_ = true;  // the creep goes on through the rest of the band
      return;
    }
    const Real u =
        clamp(p.rate_per_s * m.static_friction_n / force_rate_n_s, Real(0), p.max_command);
    built_n_ += u * force_rate_n_s * dt_s;
    command_ = direction * u;
  }

  // The command beyond the overlap this tick (0: no build).
  Real command() const { return command_; }
  bool building() const { return command_ != Real(0); }

 private:
  Real direction_ = 0;     // sign of the error of this approach
  Real last_motion_ = 0;   // sign of the last speed above the rest speed
  Real rest_s_ = 0;        // at rest for this long in this approach
  Real rest_e_m_ = 0;      // the error where the piston rests (or last slid to)
  Real progress_e_m_ = 0;  // |error| at the last progress towards the target
  Real built_n_ = 0;       // force this build has added (without pressures)
  Real drive_n_ = 0;       // low-passed pressure force plus load
  bool done_ = false;      // the margin was reached in this approach
  bool primed_ = false;    // drive_n_ holds a reading
  Real command_ = 0;
};

}  // namespace servopneu::fw::control
