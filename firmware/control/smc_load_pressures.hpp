#pragma once
// Per-direction flow gain predicted from the declared load (product law, product_smc.hpp),
// for a unit without pressure sensors: the chamber pressures a closed-centre valve holds
// the piston with, predicted from the axis model and the load the unit is told
// (pneumatic_axis_model.hpp, AxisLoad), and the valve's speed per unit command in each
// direction at those pressures (smc_flow_gain.hpp's ISO 6358 flows).
//
// Why: under a spring load the chambers sit far from the mean pressure the schedule
// linearizes at (2 kN/m at 30 mm on the dsnu25, 4 bar: A at 1.29 bar, B at 4.74 bar
// absolute), and the valve gives about twice the nominal speed per command where the load
// assists and half where it opposes (docs/product-law-log.md, "Spring loads"): the assisted moves
// lurch past the target, the opposed ones creep and end short. With pressure sensors the
// flow gain takes the scale from the measured pressures; without them the encoder shows
// nothing of the load at rest, but the load is part of the axis the unit is set up for.
//
// The prediction, at the filtered piston position y (friction unloaded, as at rest):
//   p_a A_a - p_b A_b - p_atm (A_a - A_b) = -F_load(y)       force balance
//   (p_a + p_b) / 2 = p_m = (p_s + p_atm) / 2                  mean pressure
// The mean: the closed centre's leakage feeds both chambers from supply and vents both to
// exhaust alike, so their mean settles near the middle of supply and exhaust, which is where
// the schedule linearizes too (measured on the twin: 3.01-3.26 bar absolute at 4 bar gauge
// through a spring move's lurches and creep, 3.013 the middle). A load beyond the
// supply's reach leaves both chambers at their limits (atmosphere and supply).
//
// The scale on a command u is K_v(direction, unloaded)/K_v(direction, predicted), both at
// y: the law's gains were set on unloaded axes at the mean pressure, so an axis without a
// declared load (or with the part off) is left exactly as it was, and only what the load
// changes is corrected. K_v = K_q/(K + k_spring) with spring_stiffness on (the mechanical
// spring is in parallel with the air spring: at steady speed the chambers must also follow
// the spring's force rate k v), K_q/K without. Bounded by flow_gain.max_ratio either way.
#include <cmath>

#include "firmware/control/control_math.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/control/smc_flow_gain.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct LoadPressuresParams {
  // On by default: it acts only without pressure readings and with a load declared; on
  // product.toml it passed 85.3 -> 88.5 %, on the long moves 89.2 -> 89.9 %, the perturbed
  // twins 77.3 -> 78.9 % (docs/product-law-log.md, "Load-predicted flow gain").
  bool enabled = true;
  // The declared spring rate added to the air spring's stiffness in the speed per command.
  // Off: on product.toml it passes 19 moves more (89.4 %) but 11 fewer on the long moves
  // and overshoots more (moves above 0.5 mm 89 -> 101 on the two grids, max 20 -> 30 mm).
  bool spring_stiffness = false;
  // The learned speed gain (smc_speed_gain_learner.hpp) on top of the prediction, learning
  // what is left of the gain after it; 0: the prediction replaces it where a load is
  // declared (the long moves need the learner: 83.0 % without it).
  bool learned_on_top = true;
  // Bound of the predicted upscale (the opposed direction, scale > 1), within
  // flow_gain.max_ratio: near supply the filling flow falls steeply with the chamber's
  // pressure, so a prediction at rest overstates what a moving piston's chamber lacks, and
  // on the light axes near their ends the raised loop gain rings at w_n.
  Real max_upscale = Real(4);
  // The upscale also at most this times what the reaching bandwidth leaves of the speed
  // loop's gain, reaching_bandwidth / (k_s w_n), and at least 1; 0: no such bound.
  Real upscale_bandwidth_factor = Real(0);
};

template <typename Real>
constexpr bool valid(const LoadPressuresParams<Real>& p) {
  return p.max_upscale >= Real(1) && p.max_upscale <= Real(100) &&
         p.upscale_bandwidth_factor >= Real(0) && p.upscale_bandwidth_factor <= Real(100);
}

template <typename Real = float>
struct ChamberPressures {
  Real a_pa = 0;  // absolute
  Real b_pa = 0;
};

// The chamber pressures at rest that carry the load force load_n (along +x) at the mean
// pressure (supply + atmosphere)/2, each within [atmosphere, supply].
template <typename Real>
ChamberPressures<Real> rest_chamber_pressures(const PneumaticAxisModel<Real>& m, Real load_n) {
  const PistonAreas<Real> areas = piston_areas(m);
  const Real aa = areas.a_m2;
  const Real ab = areas.b_m2;
  const Real atm = m.atmospheric_pa;
  const Real ps = m.supply_pa;
  const Real mean = (ps + atm) / Real(2);
  // The pressure force the chambers must give: p_a A_a - p_b A_b - atm (A_a - A_b) = needed.
  const Real needed = -load_n;
  const Real rod_n = atm * (aa - ab);
  ChamberPressures<Real> p;
  p.b_pa = (Real(2) * mean * aa - needed - rod_n) / (aa + ab);
  p.a_pa = Real(2) * mean - p.b_pa;
  // At the mean p_a + p_b = p_s + p_atm, so one chamber leaves [atmosphere, supply] exactly
  // when the other does: the load is then beyond the supply's reach and both chambers sit at
  // their limits.
  p.a_pa = clamp(p.a_pa, atm, ps);
  p.b_pa = clamp(p.b_pa, atm, ps);
  return p;
}

// True when the declared load has any force or rate to predict from (else the part is 1).
template <typename Real>
constexpr bool load_declared(const AxisLoad<Real>& l) {
  return l.spring_n_per_m != Real(0) || l.spring_preload_n != Real(0) ||
         l.inclination_deg != Real(0);
}

// The speed per unit command in each direction with the chambers at (pa, pb), the
// declared spring's rate added to the air spring's with spring_stiffness.
template <typename Real>
DirectionalSpeedGain<Real> loaded_speed_gain(const PneumaticAxisModel<Real>& m, Real y_m,
                                             ChamberPressures<Real> p, Real spring_n_per_m) {
  const ForcePlant<Real> plant = force_plant(m, y_m, p.a_pa, p.b_pa);
  const Real k = plant.stiffness_n_per_m + spring_n_per_m;
  return {plant.rate_up_n_s / k, plant.rate_down_n_s / k};
}

// The factor on a command u of the law (sign: its direction), 1 when off, without a
// declared load or for u = 0; within [1/max_ratio, min(max_ratio, max_upscale)], the
// upscale also bounded by upscale_bandwidth_factor * loop_headroom (at least 1).
template <typename Real>
Real load_flow_gain_scale(const LoadPressuresParams<Real>& p, const AxisLoad<Real>& load,
                          const PneumaticAxisModel<Real>& m, Real max_ratio, Real y_m, Real u,
                          Real loop_headroom = Real(1e6)) {
  if (!p.enabled || u == Real(0) || !load_declared(load) || !std::isfinite(y_m)) return Real(1);
  const Real mean = (m.supply_pa + m.atmospheric_pa) / Real(2);
  const DirectionalSpeedGain<Real> unloaded =
      loaded_speed_gain(m, y_m, ChamberPressures<Real>{mean, mean}, Real(0));
  const DirectionalSpeedGain<Real> loaded =
      loaded_speed_gain(m, y_m, rest_chamber_pressures(m, load_force_n(m, load, y_m)),
                        p.spring_stiffness ? load.spring_n_per_m : Real(0));
  const Real kv = u > Real(0) ? loaded.plus_m_s : loaded.minus_m_s;
  const Real kv_ref = u > Real(0) ? unloaded.plus_m_s : unloaded.minus_m_s;
  Real up = p.max_upscale < max_ratio ? p.max_upscale : max_ratio;
  if (p.upscale_bandwidth_factor > Real(0)) {
    const Real bound = p.upscale_bandwidth_factor * loop_headroom;
    if (bound < up) up = bound > Real(1) ? bound : Real(1);
  }
  if (!(kv > Real(0))) return up;  // that port is closed: no flow to be had
  return clamp(kv_ref / kv, Real(1) / max_ratio, up);
}

}  // namespace servopneu::fw::control
