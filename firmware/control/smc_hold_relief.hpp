#pragma once
// Hold relief (product law, product_smc.hpp): when the end-game's hold closes the valve on
// the target count, the force the law built up while the piston was stuck is taken back
// by a short reverse command, so that the piston does not break away out of the hold.
//
// Why: the last counts are reached in pre-sliding. The creep (or the line's small
// command) raises the chamber force while the seal holds the piston; the piston creeps a
// few counts elastically and reaches the target with the friction close to its static
// value. Closing the valve there keeps that force in the chambers (and the spool, which
// lags the command, lets a little more in): the seal breaks away a few milliseconds later
// and the piston lurches tens of counts past the target, out of the hold, and the cycle
// repeats from the other side (the end-game's limit cycle, docs/product-law-log.md).
//
// How much to take back, without pressure sensors: while the piston is at rest the valve's
// flow goes into force, not motion (dF/dt = K_q u_eff, pneumatic_axis_model.hpp), so the
// command beyond the spool overlap, integrated over the time at rest, measures the force
// built since the piston last stopped (in command-seconds). On entering the hold, the law
// sends fraction of that integral back at amplitude (beyond the overlap) the other way;
// then the valve is at its closed centre. A piston that moved (faster than the rest
// speed) starts the integral again: the force that stopped it is the friction's.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct HoldReliefParams {
  // Off by default: on product.toml it passed fewer moves at every setting tried (83.2 %
  // off; fraction 0.1-1 at amplitude 0.01-0.05: 74.4-82.8 %, docs/product-law-log.md, "Hold
  // relief"): the piston springs back out of the count as the seal's pre-sliding unloads.
  bool enabled = false;
  Real fraction = Real(0.5);    // of the command-time built up at rest, taken back
  Real amplitude = Real(0.05);  // of the reverse command, beyond the spool overlap
};

template <typename Real>
constexpr bool valid(const HoldReliefParams<Real>& p) {
  return p.fraction >= Real(0) && p.fraction <= Real(2) && p.amplitude > Real(0) &&
         p.amplitude <= Real(1);
}

template <typename Real = float>
class HoldRelief {
 public:
  void reset() {
    built_ = 0;
    left_ = 0;
  }

  // Every tick outside the hold: u_out the command sent to the valve, overlap the spool's
  // dead band; at_rest from the speed estimate.
  void track(Real u_out, Real overlap, bool at_rest, Real dt_s) {
    left_ = 0;
    if (!at_rest) {
      built_ = 0;
      return;
    }
    const Real beyond = std::fabs(u_out) - overlap;
    if (beyond > Real(0)) built_ += sign(u_out) * beyond * dt_s;
  }

  // The hold begins: what is to be taken back.
  void start(const HoldReliefParams<Real>& p) {
    left_ = p.enabled ? p.fraction * built_ : Real(0);
    built_ = 0;
  }

  // Every tick in the hold: the command beyond the overlap (0 once the relief is done; the
  // caller adds the overlap in the command's direction).
  Real command(const HoldReliefParams<Real>& p, Real dt_s) {
    if (left_ == Real(0) || dt_s <= Real(0)) return Real(0);
    const Real step = p.amplitude * dt_s;
    const Real direction = sign(left_);
    if (std::fabs(left_) <= step) {
      const Real last = -left_ / dt_s;  // the remainder within this tick, at a lower amplitude
      left_ = 0;
      return last;
    }
    left_ -= direction * step;
    return -direction * p.amplitude;
  }

  bool relieving() const { return left_ != Real(0); }
  Real built() const { return built_; }

 private:
  Real built_ = 0;  // command-seconds beyond the overlap since the piston last moved
  Real left_ = 0;   // still to be taken back
};

}  // namespace servopneu::fw::control
