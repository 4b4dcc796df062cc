#pragma once
// The unit's nominal model of its axis, and the linearized dynamics it implies at a piston
// position: what the product law schedules its gains on. The model is configuration (the
// axis's data sheet values, or later the unit's commissioning), never the twin's state.
//
// Around a rest point with both chambers at the mean pressure p_m (a closed-centre valve
// holds the load with the pressure difference, their mean stays near the middle of supply
// and exhaust), the axis is third order (e.g. Richer and Hurmuzlu 2000, linearized):
//   M a = F - F_load,   dF/dt = K_q u_eff - K v
//   K   = n p_m (A_a^2 / V_a(x) + A_b^2 / V_b(x))             pneumatic stiffness, N/m
//   K_q = n R T (qm_in + qm_out)/2 (A_a/V_a(x) + A_b/V_b(x))  force rate per unit command
// with qm_in (supply -> A at p_m) and qm_out (B at p_m -> exhaust) the ISO 6358 mass flows
// of the fully open spool, and u_eff the command beyond the spool overlap, rescaled to
// [0, 1]. Hence the air-spring frequency w_n = sqrt(K/M) and the speed the valve gives per
// unit command once the air spring has settled, K_v = K_q/K (m/s). Both change several-fold
// over the stroke (the dead volumes are small), with payload (w_n ~ 1/sqrt(M)) and supply.
#include <cmath>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct PneumaticAxisModel {
  // Defaults: the dsnu25 reference axis (DSNU-25-200 with MPYE-5-1/8-HF, 6 bar gauge).
  Real bore_m = Real(0.025);
  Real rod_m = Real(0.010);  // 0 for a rodless cylinder (both areas equal)
  Real stroke_m = Real(0.2);
  Real dead_volume_a_m3 = Real(10e-6);  // cap side, with tubing
  Real dead_volume_b_m3 = Real(10e-6);  // rod side, with tubing
  Real moving_mass_kg = Real(0.2);      // piston and rod plus the payload the unit is told
  Real supply_pa = Real(7.013e5);       // absolute
  Real atmospheric_pa = Real(1.013e5);
  Real valve_conductance_m3_per_s_pa = Real(2.83e-8);  // ISO 6358 C at full opening
  Real valve_critical_ratio = Real(0.25);              // ISO 6358 b
  Real valve_overlap = Real(0.015);                    // spool dead band, fraction of travel
  Real friction_n = Real(18);                          // seal (Coulomb) friction, nominal
  Real polytropic_index = Real(1.2);
  Real temperature_k = Real(293.15);
  // Seal breakaway (static) friction, nominal: the force a piston at rest needs before it
  // slides (friction_n is what holds it back once it slides). The end-game builds the force
  // fast up to a margin below it while the piston is stuck (smc_stuck_build.hpp); 0: unknown.
  Real static_friction_n = Real(25);
};

template <typename Real>
constexpr bool valid(const PneumaticAxisModel<Real>& m) {
  return m.bore_m > Real(0) && m.bore_m < Real(1) && m.rod_m >= Real(0) && m.rod_m < m.bore_m &&
         m.stroke_m > Real(0) && m.stroke_m < Real(10) && m.dead_volume_a_m3 > Real(0) &&
         m.dead_volume_a_m3 < Real(1) && m.dead_volume_b_m3 > Real(0) &&
         m.dead_volume_b_m3 < Real(1) && m.moving_mass_kg > Real(0) &&
         m.moving_mass_kg < Real(1e4) && m.atmospheric_pa > Real(1e4) &&
         m.supply_pa > m.atmospheric_pa * Real(1.2) && m.supply_pa < Real(5e6) &&
         m.valve_conductance_m3_per_s_pa > Real(0) &&
         m.valve_conductance_m3_per_s_pa < Real(1e-5) && m.valve_critical_ratio >= Real(0) &&
         m.valve_critical_ratio < Real(1) && m.valve_overlap >= Real(0) &&
         m.valve_overlap < Real(0.5) && m.polytropic_index >= Real(1) &&
         m.polytropic_index <= Real(1.4) && m.temperature_k > Real(200) &&
         m.temperature_k < Real(400) && m.static_friction_n >= Real(0) &&
         m.static_friction_n < Real(1e5);
}

template <typename Real = float>
struct AxisOperatingPoint {
  Real stiffness_n_per_m = 0;        // K
  Real natural_frequency_rad_s = 0;  // w_n = sqrt(K/M)
  Real force_rate_n_per_s = 0;       // K_q, per unit command beyond the overlap
  Real velocity_gain_m_s = 0;        // K_v = K_q/K
};

namespace detail {

// ISO 6358 flow function phi(r) of a pressure ratio r = p_down/p_up (1 when choked).
template <typename Real>
Real iso6358_flow_function(Real r, Real b) {
  if (r <= b) return Real(1);
  if (r >= Real(1)) return Real(0);
  const Real x = (r - b) / (Real(1) - b);
  return std::sqrt(Real(1) - x * x);
}

}  // namespace detail

// The piston's two effective areas (the rod takes its cross-section from the rod side).
template <typename Real = float>
struct PistonAreas {
  Real a_m2 = 0;  // cap side
  Real b_m2 = 0;  // rod side (= a for a rodless cylinder)
};

template <typename Real>
PistonAreas<Real> piston_areas(const PneumaticAxisModel<Real>& m) {
  constexpr Real kPi = Real(3.14159265358979);
  PistonAreas<Real> areas;
  areas.a_m2 = kPi * m.bore_m * m.bore_m / Real(4);
  areas.b_m2 = m.rod_m > Real(0) ? areas.a_m2 - kPi * m.rod_m * m.rod_m / Real(4) : areas.a_m2;
  return areas;
}

// The pressure force on the piston along +x from the chamber pressures (the rod's
// cross-section sees the atmosphere).
template <typename Real>
Real pressure_force_n(const PneumaticAxisModel<Real>& m, Real pa_pa, Real pb_pa) {
  const PistonAreas<Real> areas = piston_areas(m);
  return pa_pa * areas.a_m2 - pb_pa * areas.b_m2 - m.atmospheric_pa * (areas.a_m2 - areas.b_m2);
}

// The linearized axis at piston position y_m (clamped into the stroke).
template <typename Real>
AxisOperatingPoint<Real> operating_point(const PneumaticAxisModel<Real>& m, Real y_m) {
  constexpr Real kGasConstant = Real(287);
  constexpr Real kReferenceDensity = Real(1.185);  // ISO 6358 rho_0, kg/m^3
  const Real x = y_m < Real(0) ? Real(0) : (y_m > m.stroke_m ? m.stroke_m : y_m);
  const PistonAreas<Real> areas = piston_areas(m);
  const Real area_a = areas.a_m2;
  const Real area_b = areas.b_m2;
  const Real volume_a = m.dead_volume_a_m3 + area_a * x;
  const Real volume_b = m.dead_volume_b_m3 + area_b * (m.stroke_m - x);
  const Real mean_pa = (m.supply_pa + m.atmospheric_pa) / Real(2);
  const Real n = m.polytropic_index;
  const Real b = m.valve_critical_ratio;
  const Real flow_scale = m.valve_conductance_m3_per_s_pa * kReferenceDensity;
  const Real qm_in =
      flow_scale * m.supply_pa * detail::iso6358_flow_function(mean_pa / m.supply_pa, b);
  const Real qm_out =
      flow_scale * mean_pa * detail::iso6358_flow_function(m.atmospheric_pa / mean_pa, b);

  AxisOperatingPoint<Real> op;
  op.stiffness_n_per_m = n * mean_pa * (area_a * area_a / volume_a + area_b * area_b / volume_b);
  op.natural_frequency_rad_s = std::sqrt(op.stiffness_n_per_m / m.moving_mass_kg);
  // Mean of the two directions (+u fills A and exhausts B, -u the reverse).
  op.force_rate_n_per_s = n * kGasConstant * m.temperature_k * (qm_in + qm_out) / Real(2) *
                          (area_a / volume_a + area_b / volume_b);
  op.velocity_gain_m_s = op.force_rate_n_per_s / op.stiffness_n_per_m;
  return op;
}

// The force's dynamics per the axis model at measured pressures (pa, pb) and position y:
// dF/dt = K_q u - K v with K_q per direction (force control, the law's flow gain).
template <typename Real = float>
struct ForcePlant {
  Real rate_up_n_s = 0;    // K_q for u > 0 (supply -> A, B -> exhaust)
  Real rate_down_n_s = 0;  // K_q for u < 0 (supply -> B, A -> exhaust), as a magnitude
  Real stiffness_n_per_m = 0;
};

template <typename Real>
ForcePlant<Real> force_plant(const PneumaticAxisModel<Real>& m, Real y_m, Real pa_pa, Real pb_pa) {
  constexpr Real kGasConstant = Real(287);
  constexpr Real kReferenceDensity = Real(1.185);  // ISO 6358 rho_0, kg/m^3
  const PistonAreas<Real> areas = piston_areas(m);
  const Real x = clamp(y_m, Real(0), m.stroke_m);
  const Real volume_a = m.dead_volume_a_m3 + areas.a_m2 * x;
  const Real volume_b = m.dead_volume_b_m3 + areas.b_m2 * (m.stroke_m - x);
  // Pressures kept inside [atmosphere, supply]: a sensor's noise beyond them is no flow.
  const Real pa = clamp(pa_pa, m.atmospheric_pa, m.supply_pa);
  const Real pb = clamp(pb_pa, m.atmospheric_pa, m.supply_pa);
  const Real b = m.valve_critical_ratio;
  const Real c = m.valve_conductance_m3_per_s_pa * kReferenceDensity;
  const auto in = [&](Real p) {
    return c * m.supply_pa * detail::iso6358_flow_function(p / m.supply_pa, b);
  };
  const auto out = [&](Real p) {
    return c * p * detail::iso6358_flow_function(m.atmospheric_pa / p, b);
  };
  const Real nrt = m.polytropic_index * kGasConstant * m.temperature_k;
  ForcePlant<Real> plant;
  plant.rate_up_n_s = nrt * (areas.a_m2 * in(pa) / volume_a + areas.b_m2 * out(pb) / volume_b);
  plant.rate_down_n_s = nrt * (areas.a_m2 * out(pa) / volume_a + areas.b_m2 * in(pb) / volume_b);
  plant.stiffness_n_per_m = m.polytropic_index * (pa * areas.a_m2 * areas.a_m2 / volume_a +
                                                  pb * areas.b_m2 * areas.b_m2 / volume_b);
  return plant;
}

// The load the axis carries besides its moving mass, as the unit is told it (the user
// declares it as the payload is declared; the unit's setup fills it from the scenario's
// nominal values): a spring with preload and the axis's inclination. The product law
// predicts from it the chamber pressures a closed-centre valve holds the piston with
// (smc_load_pressures.hpp). Zero: no spring, horizontal (the model without a load).
template <typename Real = float>
struct AxisLoad {
  Real spring_n_per_m = 0;          // spring rate, pushes towards -x as x grows
  Real spring_rest_position_m = 0;  // piston position where the spring force is the preload
  Real spring_preload_n = 0;        // spring force at the rest position (towards -x)
  Real inclination_deg = 0;         // 0 horizontal, 90 vertical with the rod up
};

template <typename Real>
constexpr bool valid(const AxisLoad<Real>& l) {
  return l.spring_n_per_m >= Real(0) && l.spring_n_per_m < Real(1e7) &&
         l.spring_rest_position_m > Real(-10) && l.spring_rest_position_m < Real(10) &&
         l.spring_preload_n > Real(-1e6) && l.spring_preload_n < Real(1e6) &&
         l.inclination_deg >= Real(-90) && l.inclination_deg <= Real(90);
}

// The declared load's force on the piston along +x at y_m: gravity on the model's moving
// mass (payload included) and the spring, -(preload + k (y - y_rest)).
template <typename Real>
Real load_force_n(const PneumaticAxisModel<Real>& m, const AxisLoad<Real>& l, Real y_m) {
  constexpr Real kGravity = Real(9.80665);
  constexpr Real kDegree = Real(3.14159265358979) / Real(180);
  const Real gravity_n = -m.moving_mass_kg * kGravity * std::sin(l.inclination_deg * kDegree);
  return gravity_n - (l.spring_preload_n + l.spring_n_per_m * (y_m - l.spring_rest_position_m));
}

}  // namespace servopneu::fw::control
