#pragma once
// Creep pause of the product law's end-game (product_smc.hpp): while the piston creeps
// towards the target near it, the valve goes to its closed centre, so that the force that
// moves it stops growing before it reaches the seal's breakaway force.
//
// Why (docs/product-law-log.md, "Creep pause"): after the profile the piston stops a few tenths of
// a millimetre short; the end-game's creep and the line then build the chamber force while
// the piston creeps towards the target at 1-3 mm/s with the friction rising towards its
// static value (dsnu25, 0 kg, 7 bar, 100 -> 99 mm: 99.24 -> 99.05 mm in 0.2 s, the
// friction 19 -> 24.5 N). That speed is below one count per tick, so the speed estimate
// reads 0 between the counts and the creep keeps growing until the seal lets go at static
// friction: the excess over Coulomb friction lurches the piston 0.3 mm past, and the same
// from the other side, a limit cycle to the run's end. The counts themselves show the
// creep: each count the reading advances towards the target starts a pause of window_s in
// which no air flows, the piston creeps on with the force it has, and the force is raised
// again only once it has stopped advancing for window_s.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct CreepPauseParams {
  bool enabled = false;
  Real window_s = Real(0.02);  // closed centre this long after each count of progress
  // Only below this speed estimate: a faster piston is braked by the line and the
  // end-game's brakes, not left to run on a closed valve.
  Real max_speed_m_s = Real(0.01);
};

template <typename Real>
constexpr bool valid(const CreepPauseParams<Real>& p) {
  return p.window_s >= Real(0) && p.window_s < Real(10) && p.max_speed_m_s >= Real(0) &&
         p.max_speed_m_s < Real(10);
}

template <typename Real = float>
class CreepPause {
 public:
  void reset() {
    primed_ = false;
    pausing_ = false;
    left_s_ = 0;
    best_counts_ = 0;
    side_ = 0;
  }

  // One tick. active: the end-game creeps (the profile has ended, the error within
  // near_band, not holding); e_m the error from the reading, count_m the sensor's count.
  void update(const CreepPauseParams<Real>& p, bool active, Real e_m, Real v_m_s, Real count_m,
              Real dt_s) {
    if (!p.enabled || !active || !(count_m > Real(0))) {
      reset();
      return;
    }
    const Real abs_counts = std::fabs(e_m) / count_m;
    const Real side = sign(e_m);
    if (!primed_ || side != side_) {
      // A new approach (or the piston crossed the target): progress counts from here.
      primed_ = true;
      side_ = side;
      best_counts_ = abs_counts;
      left_s_ = 0;
    } else if (abs_counts <= best_counts_ - Real(0.5)) {
      best_counts_ = abs_counts;  // a count nearer than ever in this approach
      left_s_ = p.window_s;
    } else {
      left_s_ = left_s_ > dt_s ? left_s_ - dt_s : Real(0);
    }
    pausing_ = left_s_ > Real(0) && std::fabs(v_m_s) <= p.max_speed_m_s;
  }

  bool pausing() const { return pausing_; }

 private:
  bool primed_ = false;
  bool pausing_ = false;
  Real left_s_ = 0;
  Real best_counts_ = 0;  // nearest |error| of this approach, counts
  Real side_ = 0;         // sign of the error this approach started from
};

}  // namespace servopneu::fw::control
