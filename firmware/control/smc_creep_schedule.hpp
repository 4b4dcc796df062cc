#pragma once
// The end-game's creep (smc_endgame.hpp) scheduled from the axis model's valve: the creep
// is set in command units (creep_rate, creep_max beyond the overlap), but what frees a
// piston stuck a few counts off is the force the command builds in the chambers, at the
// force rate K_q per unit command (operating_point(), pneumatic_axis_model.hpp). K_q is
// the valve's conductance over the chamber volumes: on the commissioning campaign's twins
// it spans 1.6-110 kN/s at mid-stroke (M5 on the long dgpl25 to 1/4 on the dsnu25), against
// 28.6 kN/s for the nominal model the creep's figures were set on. On an M5 valve the creep
// at creep_max built 30-40 N/s, so a piston that needed its pressure force swung by static
// plus Coulomb friction (80 N on a dgpl25 at friction x1.7) stayed a few counts off for
// the rest of the move (docs/commissioning.md, "campaign law pass"). The creep is scaled by
// reference_force_rate / K_q(y), so that it builds the force at the rate it was set for on
// the nominal axis; bounded to [1, max_gain]: a larger valve keeps the creep as it was.
// Not on the on/off valves (the unit's actuator_kind 1 sets pulsed_actuator): their
// modulator turns the creep into pulses of at least its minimum width, so a faster creep
// reaches the first pulse sooner but builds no finer force; measured on 2026-12-24
// (docs/onoff.md's grids, docs/commissioning.md "campaign law pass, the ring guard") the
// schedule passed 59 of onoff.toml's 96 moves against 62 without it, and 282 against 293
// of a wider on/off grid of 576.
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct CreepScheduleParams {
  bool enabled = true;
  // K_q per unit command of the nominal model (PneumaticAxisModel<>{}) at mid-stroke, the
  // axis the creep's rate and bound were set on, N/s.
  Real reference_force_rate_n_s = Real(28646);
  Real max_gain = Real(20);  // bound of the scale, -
  // Set by the unit from its actuator (not a parameter object): true on the on/off valves.
  bool pulsed_actuator = false;
};

template <typename Real>
constexpr bool valid(const CreepScheduleParams<Real>& p) {
  return p.reference_force_rate_n_s > Real(0) && p.reference_force_rate_n_s < Real(1e9) &&
         p.max_gain >= Real(1) && p.max_gain <= Real(1000);
}

// The factor on the creep command: reference / K_q, K_q = 1/u_per_n_s the model's force
// rate per unit command at the piston (smc_schedule.hpp); 1 when off or without a model.
template <typename Real>
Real creep_gain(const CreepScheduleParams<Real>& p, Real u_per_n_s) {
  if (!p.enabled || p.pulsed_actuator || !(u_per_n_s > Real(0))) return Real(1);
  return clamp(p.reference_force_rate_n_s * u_per_n_s, Real(1), p.max_gain);
}

}  // namespace servopneu::fw::control
