#pragma once
// Per-direction flow gain from the chamber pressures (product law, product_smc.hpp): the
// command the law computes for the nominal axis, rescaled by how much speed the valve
// really gives per unit command in the direction it is sent, at the pressures the
// chambers are at.
//
// Why: the schedule (smc_schedule.hpp) linearizes at the mean pressure in both chambers,
// which is where a closed-centre valve holds a light load. Under a spring load (2 kN/m,
// 140 N at 30 mm from the spring's rest) the chambers sit at strongly different pressures:
// at 30 mm on the dsnu25 at 4 bar, A at 1.3 bar and B at 4.7 bar absolute (docs/product-law-log.md,
// "Spring loads"). A command towards +x then fills A from near atmosphere (choked) and
// exhausts B from near supply (choked): several times the nominal force rate, so the
// assisted move lurches and overshoots. A command towards -x fills B, already within
// 0.3 bar of supply, and exhausts A from 1.3 bar: a fraction of the nominal, so the move
// against the spring crawls and ends short. With the pressures measured, the force rate of
// each direction is the model's ISO 6358 flows at those pressures:
//   +u: K_q+ = n R T (qm(p_s -> p_a) A_a/V_a + qm(p_b -> p_atm) A_b/V_b)
//   -u: K_q- = n R T (qm(p_s -> p_b) A_b/V_b + qm(p_a -> p_atm) A_a/V_a)
// and the air-spring stiffness K = n (p_a A_a^2/V_a + p_b A_b^2/V_b). The command is
// scaled by K_v(nominal)/K_v(direction), K_v = K_q/K, bounded to [1/max_ratio, max_ratio]
// (a pressure reading at a port that the flow function calls closed, p_a = p_s, must not
// ask for an unbounded command). Needs the pressure sensors (has_pressures); without them
// the scale is 1 and the law is the one without this part.
#include <cmath>

#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct FlowGainParams {
  // On by default: it acts only where the pressures are read (scale 1 without them), and
  // with pressure sensors it passed more moves on all four product grids.
  bool enabled = true;
  Real max_ratio = Real(4);  // bound of the correction either way, -
  // Time constant of the low-pass on the pressures the scale is taken from: the load's
  // asymmetry is quasi-static, the swings of a move at the air-spring frequency are not,
  // and a scale that follows them feeds them back. With pressure sensors, 0 / 0.05 / 0.2 /
  // 1 s passed 89.2 / 89.6 / 89.2 / 89.8 % on product.toml, 74.5 / 77.8 / 78.9 / 78.9 % on
  // the perturbed twins, 95.8 / 97.9 / 97.9 / 89.6 % on the quick grid and 85.1 / 84.0 /
  // 85.9 / 83.2 % on the long moves (docs/product-law-log.md, "Spring loads").
  Real filter_s = Real(0.2);
};

template <typename Real>
constexpr bool valid(const FlowGainParams<Real>& p) {
  return p.max_ratio >= Real(1) && p.max_ratio <= Real(100) && p.filter_s >= Real(0) &&
         p.filter_s <= Real(10);
}

template <typename Real = float>
struct DirectionalSpeedGain {
  Real plus_m_s = 0;   // K_v for a command towards +x (fills A, exhausts B)
  Real minus_m_s = 0;  // K_v for a command towards -x (fills B, exhausts A)
};

// The speed per unit command (beyond the overlap) in each direction at the measured
// absolute chamber pressures, piston at y_m (clamped into the stroke).
template <typename Real>
DirectionalSpeedGain<Real> directional_speed_gain(const PneumaticAxisModel<Real>& m, Real y_m,
                                                  Real pa_pa, Real pb_pa) {
  const ForcePlant<Real> plant = force_plant(m, y_m, pa_pa, pb_pa);
  return {plant.rate_up_n_s / plant.stiffness_n_per_m,
          plant.rate_down_n_s / plant.stiffness_n_per_m};
}

// The factor on a command u of the law (sign: its direction): K_v(nominal at y)/K_v(that
// direction at the measured pressures), within [1/max_ratio, max_ratio]; 1 when off, without
// pressures or for u = 0.
template <typename Real>
Real flow_gain_scale(const FlowGainParams<Real>& p, const PneumaticAxisModel<Real>& m, Real y_m,
                     bool has_pressures, Real pa_pa, Real pb_pa, Real u) {
  if (!p.enabled || !has_pressures || u == Real(0) || !std::isfinite(pa_pa) ||
      !std::isfinite(pb_pa))
    return Real(1);
  const DirectionalSpeedGain<Real> g = directional_speed_gain(m, y_m, pa_pa, pb_pa);
  const Real kv = u > Real(0) ? g.plus_m_s : g.minus_m_s;
  const Real kv_nominal = operating_point(m, y_m).velocity_gain_m_s;
  const Real lo = Real(1) / p.max_ratio;
  if (!(kv > Real(0))) return p.max_ratio;  // that port is closed: no flow to be had
  return clamp(kv_nominal / kv, lo, p.max_ratio);
}

// The chamber pressures the scale is taken from: the readings low-passed with filter_s,
// primed with the first reading (after reset, or after ticks without pressures).
template <typename Real = float>
class FlowGainPressures {
 public:
  void reset() { primed_ = false; }

  void update(const FlowGainParams<Real>& p, bool has_pressures, Real pa_pa, Real pb_pa,
              Real dt_s) {
    if (!has_pressures || !std::isfinite(pa_pa) || !std::isfinite(pb_pa)) {
      primed_ = false;
      return;
    }
    if (!primed_) {
      pa_pa_ = pa_pa;
      pb_pa_ = pb_pa;
      primed_ = true;
      return;
    }
    pa_pa_ = lowpass_step(pa_pa_, pa_pa, dt_s, p.filter_s);
    pb_pa_ = lowpass_step(pb_pa_, pb_pa, dt_s, p.filter_s);
  }

  bool valid() const { return primed_; }
  Real pa_pa() const { return pa_pa_; }
  Real pb_pa() const { return pb_pa_; }

 private:
  bool primed_ = false;
  Real pa_pa_ = 0;
  Real pb_pa_ = 0;
};

}  // namespace servopneu::fw::control
