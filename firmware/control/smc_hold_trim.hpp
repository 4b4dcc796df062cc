#pragma once
// Hold trim (product law, product_smc.hpp): while the end-game holds and the reading has
// left the target's count (but not the hold), a small force rate towards the target, so that
// the piston is brought back within the seal's pre-sliding range instead of by a new approach.
//
// Why: in the hold the valve sits at its closed centre, and its leakage fills both chambers
// towards a level of their own. The pressure force drifts a few newtons per second, and the
// seal, which holds the piston elastically (pre-sliding: about a micrometre per newton),
// lets it creep with that force: with the 1 um absolute transducer a settled dnc32 creeps
// 2 um/s, the reading steps one count, then two, the hold is left and the end-game's creep
// starts a new approach, which breaks the seal free now and then and which, on a settled
// piston, ends the run two counts off as often as not (docs/product-law-log.md, "The hold's
// drift"). The trim answers the first count instead: a force rate of force_rate (beyond the
// spool's overlap, through the model's K_q) towards the target while the reading is off the
// count, nothing while it is on it. It builds at most max_force per excursion, far below a
// seal's static friction, and stops there until the reading is back on the count (a piston
// that does not follow is left to the hold's exit). With the incremental encoder the hold's
// readings are the target's and its neighbour's (half a count either side of the piston's
// middle, within hold_enter): the trim never acts.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct HoldTrimParams {
  // On by default since 2026-12-24: with the absolute transducer the full grids pass 90 (no
  // pressure sensors) and 108 (with them) more of product.toml's 2160 moves, the quick grid
  // 48 of 48 instead of 45; the incremental encoder's results are byte-identical (it never
  // acts there), docs/product-law-log.md, "The hold's drift".
  bool enabled = true;
  Real force_rate_n_s = Real(5);  // towards the target while the reading is off its count, N/s
  Real max_force_n = Real(5);     // built at most per excursion off the count, N
};

template <typename Real>
constexpr bool valid(const HoldTrimParams<Real>& p) {
  return p.force_rate_n_s >= Real(0) && p.force_rate_n_s <= Real(1e3) && p.max_force_n >= Real(0) &&
         p.max_force_n <= Real(1e3);
}

template <typename Real = float>
class HoldTrim {
  static constexpr Real kOffCountMargin = Real(0.25);

 public:
  void reset() { built_n_ = 0; }

  // Every tick of the hold: e_counts the reading's error in counts (target - reading, from
  // the reading's middle), on_count_counts and exit_counts the hold's bands (hold_enter,
  // hold_exit), at_rest from the speed estimate. The force rate to send, N/s (its sign the
  // direction towards the target), 0 on the count. Only for a piston at rest within the
  // hold's exit band: the end-game also holds a piston still running, where it will stop.
  Real rate_n_s(const HoldTrimParams<Real>& p, Real e_counts, Real on_count_counts,
                Real exit_counts, bool at_rest, Real dt_s) {
    // A quarter count beyond the band: the readings are whole counts from the reading's middle,
    // and a reading on the band's edge (the incremental encoder's half count) computed in
    // float lies a rounding either side of it.
    const Real off = std::fabs(e_counts);
    if (!p.enabled || !at_rest || !std::isfinite(e_counts) ||
        off < on_count_counts + kOffCountMargin || off > exit_counts) {
      built_n_ = 0;
      return Real(0);
    }
    if (built_n_ >= p.max_force_n) return Real(0);
    built_n_ += p.force_rate_n_s * dt_s;
    return sign(e_counts) * p.force_rate_n_s;
  }

 private:
  Real built_n_ = 0;  // the force sent in this excursion off the count
};

}  // namespace servopneu::fw::control
