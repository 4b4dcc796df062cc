#pragma once
// Per-direction speed gain learned online, for the product law on a unit without pressure
// sensors (product_smc.hpp): what the flow gain (smc_flow_gain.hpp) takes from the chamber
// pressures, estimated instead from what the encoder and the law's own command show.
//
// Why: under a spring load the valve gives a different speed per unit command in each
// direction (2.1x the nominal K_v where the spring assists, 0.48x where it opposes, on the
// product grid's 2 kN/m spring; docs/product-law-log.md, "Spring loads"), so the assisted move
// overshoots and the opposed one ends short; without pressure sensors the flow gain does
// nothing. While the piston slides quasi-steadily (small |a|: the speed lags the command
// at the air-spring frequency while it accelerates) with the command beyond the overlap,
// v = rho K_v u_eff, u_eff the command beyond the overlap sent lag_ticks before (the
// valve's spool lag); rho is estimated per direction of that command with forgetting
// (time constant learn_time_s of sliding) and bounded to [1/max_ratio, max_ratio]. The
// command in a direction is then scaled by 1/rho of that direction. Reset to nominal (rho
// 1) by reset(), i.e. at each new law start.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct SpeedGainLearnerParams {
  // On by default: it acts only without pressure readings; passed more moves on
  // product.toml (83.2 -> 84.8 %) and product_long.toml (80.2 -> 88.0 %), the same on the
  // quick grid, 75.9 -> 75.5 % on the perturbed twins (docs/product-law-log.md, "Spring loads").
  bool enabled = true;
  Real learn_time_s = Real(0.05);   // forgetting time constant over sliding samples, s
  Real max_accel_m_s2 = Real(0.5);  // quasi-steady sample: |a| below this, m/s^2
  Real min_command = Real(0.01);    // |u_eff| beyond the overlap a sample needs, -
  // Bound of the learned upscale (a direction slower than the model, 1/rho > 1): at most
  // this times what the reaching bandwidth leaves of the speed loop's gain,
  // reaching_bandwidth / (k_s w_n), and at least 1 (product_smc.hpp). Where k_s is already
  // bounded by the air-spring frequency (the light axes near their ends) a raised command
  // is loop gain that rings at w_n. 0: no bound (max_ratio only).
  Real upscale_bandwidth_factor = Real(0);
  // A second gain, learned only from samples at least this fast, m/s, scales the line's
  // command while the piston slides at least this fast outside the end-game
  // (product_smc.hpp); 0: one gain for every speed. Why: a piston that sticks and slips in a
  // slow approach shows a fraction of the model's speed per command, and the gain learned
  // from it scales the command up to its bound; that upscale builds the force that frees a
  // stuck seal, but on a slipping piston it is loop gain, and near the cap end at 7 bar the
  // speed loop rang with it at 40-90 Hz into the end (20 mm past on product.toml;
  // docs/product-law-log.md, "The rings near the cap end").
  Real free_speed_m_s = Real(0);
};

template <typename Real>
constexpr bool valid(const SpeedGainLearnerParams<Real>& p) {
  return p.learn_time_s >= Real(0) && p.learn_time_s <= Real(10) && p.max_accel_m_s2 >= Real(0) &&
         p.max_accel_m_s2 <= Real(1e3) && p.min_command >= Real(0) && p.min_command <= Real(1) &&
         p.upscale_bandwidth_factor >= Real(0) && p.upscale_bandwidth_factor <= Real(100) &&
         p.free_speed_m_s >= Real(0) && p.free_speed_m_s <= Real(10);
}

template <typename Real = float, int LagTicks = 2>
class SpeedGainLearner {
  static_assert(LagTicks >= 1 && LagTicks <= 8, "a lag of 1-8 ticks");

 public:
  void reset() {
    rho_plus_ = Real(1);
    rho_minus_ = Real(1);
    free_plus_ = Real(1);
    free_minus_ = Real(1);
    for (Real& u : sent_) u = Real(0);
    head_ = 0;
  }

  // One tick: v_m_s, a_m_s2 the filtered speed and acceleration, kv_nominal_m_s the model's
  // K_v at the piston, overlap the nominal overlap, sliding: outside the end-game and the
  // hold. u_sent is the command sent to the valve this tick (kept for lag_ticks).
  void update(const SpeedGainLearnerParams<Real>& p, Real max_ratio, Real v_m_s, Real a_m_s2,
              Real kv_nominal_m_s, Real overlap, bool sliding, Real u_sent, Real dt_s) {
    const Real u_then = sent_[head_];  // sent LagTicks ticks ago
    sent_[head_] = u_sent;
    head_ = (head_ + 1) % LagTicks;
    if (!p.enabled || !sliding || !(kv_nominal_m_s > Real(0)) || !std::isfinite(v_m_s)) return;
    const Real u_eff = u_then > Real(0) ? u_then - overlap : u_then + overlap;
    if (u_then == Real(0) || u_eff * u_then <= Real(0) || std::fabs(u_eff) < p.min_command) return;
    // A NaN acceleration or command is no sample (a plain ">" test would let it pass).
    if (!(std::fabs(a_m_s2) <= p.max_accel_m_s2) || !(v_m_s * u_eff > Real(0))) return;
    const Real sample = v_m_s / (kv_nominal_m_s * u_eff);
    if (!std::isfinite(sample)) return;
    const Real bounded = clamp(sample, Real(1) / max_ratio, max_ratio);
    Real& rho = u_eff > Real(0) ? rho_plus_ : rho_minus_;
    rho = lowpass_step(rho, bounded, dt_s, p.learn_time_s);
    // Off (0), the free gain is never read: no second filter step on the 2 ms path.
    if (p.free_speed_m_s > Real(0) && std::fabs(v_m_s) >= p.free_speed_m_s) {
      Real& free = u_eff > Real(0) ? free_plus_ : free_minus_;
      free = lowpass_step(free, bounded, dt_s, p.learn_time_s);
    }
  }

  // The factor on a command u of the law (sign: its direction): 1/rho of that direction,
  // the free-sliding gain's for a piston at v_m_s at least free_speed fast.
  // loop_headroom: reaching_bandwidth / (k_s w_n) this tick (upscale_bandwidth_factor).
  Real scale(const SpeedGainLearnerParams<Real>& p, Real u, Real loop_headroom = Real(1e6),
             Real v_m_s = Real(0)) const {
    if (!p.enabled || u == Real(0)) return Real(1);
    const bool free = p.free_speed_m_s > Real(0) && std::fabs(v_m_s) >= p.free_speed_m_s;
    const Real rho =
        free ? (u > Real(0) ? free_plus_ : free_minus_) : (u > Real(0) ? rho_plus_ : rho_minus_);
    const Real r = Real(1) / rho;
    if (p.upscale_bandwidth_factor > Real(0) && r > Real(1)) {
      const Real bound = p.upscale_bandwidth_factor * loop_headroom;
      if (r > bound) return bound > Real(1) ? bound : Real(1);
    }
    return r;
  }

  Real rho_plus() const { return rho_plus_; }
  Real rho_minus() const { return rho_minus_; }

 private:
  Real rho_plus_ = 1;
  Real rho_minus_ = 1;
  Real free_plus_ = 1;  // from the samples at least free_speed fast
  Real free_minus_ = 1;
  Real sent_[LagTicks] = {};
  int head_ = 0;
};

}  // namespace servopneu::fw::control
