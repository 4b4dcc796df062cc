#pragma once
// The axis as an ODE ds/dt = f(t, s, command): piston, chambers, valve and friction joined.
// A pure function of time and state (the on/off valve openings are analytic in time), so any
// integrator can drive it.
#include <array>

#include "plant/axis_params.hpp"
#include "plant/chamber.hpp"
#include "plant/cylinder.hpp"
#include "plant/friction.hpp"
#include "plant/load.hpp"
#include "plant/onoff_valves.hpp"
#include "plant/orifice_flow.hpp"
#include "plant/proportional_valve.hpp"

namespace servopneu::plant {

enum StateIndex : int {
  kX = 0,       // m
  kV,           // m/s
  kPa,          // Pa abs
  kPb,          // Pa abs
  kSpool,       // -1..1
  kSpoolRate,   // 1/s
  kBristle,     // m (LuGre z)
  kMassA,       // kg
  kMassB,       // kg
  kSupplyMass,  // kg drawn from the supply, cumulative
  kStateSize
};
using StateVector = std::array<double, kStateSize>;

struct DynamicsDiagnostics {
  double acceleration_m_s2 = 0.0;
  double friction_force_n = 0.0;
  double end_stop_force_n = 0.0;
  double mdot_a_kg_s = 0.0;  // net into A
  double mdot_b_kg_s = 0.0;  // net into B
  double mdot_supply_kg_s = 0.0;
};

class AxisDynamics {
 public:
  // The components stiff_rates may give a non-zero rate (the LuGre bristle, the chambers).
  static constexpr std::array<std::size_t, 3> kStiffComponents = {kPa, kPb, kBristle};

  explicit AxisDynamics(const AxisParams& params);

  void set_proportional_command(double u_n) { u_n_ = u_n; }
  // Karnopp only: the phase every evaluation uses until the next call (by_velocity: each
  // evaluation decides from its own velocity, as the adaptive reference needs).
  void hold_karnopp_phase(KarnoppPhase phase) { karnopp_phase_ = phase; }
  OnOffValves& onoff_valves() { return onoff_; }
  const OnOffValves& onoff_valves() const { return onoff_; }

  void derivative(double t_s, const StateVector& s, StateVector& ds,
                  DynamicsDiagnostics* diagnostics = nullptr) const {
    evaluate<false>(t_s, s, ds, diagnostics, nullptr);
  }
  // The derivative and, in the same pass, -d(ds_i/dt)/d(s_i) >= 0 for the stiff components
  // (LuGre bristle, chamber pressures), 0 for the others: the linear part an exponential
  // integrator treats exactly.
  void derivative_and_stiff_rates(double t_s, const StateVector& s, StateVector& ds,
                                  StateVector& rates) const {
    evaluate<true>(t_s, s, ds, nullptr, &rates);
  }
  // Keeps a state physical after a step: spool within its travel, pressures above the floor,
  // masses non-negative.
  void project(StateVector& s) const;

  // Pneumatic force p_a*A_a - p_b*A_b - p_atm*(A_a - A_b).
  // Inline: the derivative evaluates it at every stage (1 % of a sweep as a call of its own).
  double pneumatic_force_n(double pa_pa, double pb_pa) const {
    const double aa = cylinder_.area_a_m2();
    const double ab = cylinder_.area_b_m2();
    return pa_pa * aa - pb_pa * ab - atm_pa_ * (aa - ab);
  }

  const Cylinder& cylinder() const { return cylinder_; }
  const Load& load() const { return load_; }
  const Chamber& chamber() const { return chamber_; }
  const Friction& friction() const { return friction_; }
  const OrificeFlow& orifice() const { return orifice_; }
  double moving_mass_kg() const { return mass_kg_; }
  double supply_pressure_pa() const { return supply_pa_; }
  double atmospheric_pressure_pa() const { return atm_pa_; }

 private:
  struct ChamberFlow {
    double in_kg_s = 0.0;
    double out_kg_s = 0.0;
    double from_supply_kg_s = 0.0;
    double d_net_in_dp_kg_s_pa = 0.0;  // only when asked for
  };
  template <bool kSlopes>
  ChamberFlow chamber_flow(double c_from_supply, double c_to_exhaust, double p_pa,
                           double supply_pa) const;
  template <bool kRates>
  void evaluate(double t_s, const StateVector& s, StateVector& ds, DynamicsDiagnostics* diagnostics,
                StateVector* rates) const;
  ValvePathConductances conductances(double t_s, double spool) const;

  ActuatorKind actuator_;
  Cylinder cylinder_;
  Load load_;
  Chamber chamber_;
  OrificeFlow orifice_;
  Friction friction_;
  ProportionalValve proportional_;
  OnOffValves onoff_;
  double mass_kg_;
  double inv_mass_per_kg_;
  double supply_pa_;
  double supply_lost_at_s_;
  bool tubing_swapped_;
  double atm_pa_;
  double u_n_ = 0.0;
  KarnoppPhase karnopp_phase_ = KarnoppPhase::by_velocity;
};

}  // namespace servopneu::plant
