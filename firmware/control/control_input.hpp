#pragma once
// What every control law sees each 2 ms tick, and the common shape of a law.
// Sign convention (thesis eq. 3.15, docs/control.md): e = y_d - y; positive u fills
// chamber A (cap side) and pushes the piston towards +x. u is the normalized valve command in [-1,
// 1] (0 = closed centre, +-1 = spool fully open, i.e. 10 V / 0 V at the valve).
#include <concepts>
#include <cstdint>

namespace servopneu::fw {

template <typename Real = float>
struct ControlInput {
  Real dt_s = Real(0.002);  // sampling period
  // Demand (motion/ generators) and its first two derivatives.
  Real y_d_m = 0;
  Real y_d_dot_m_s = 0;
  Real y_d_ddot_m_s2 = 0;
  // Estimated plant state (estimation/), from the quantized position.
  Real y_m = 0;
  Real v_m_s = 0;
  Real a_m_s2 = 0;
  // Errors, e = y_d - y and its derivatives.
  Real e_m = 0;
  Real e_dot_m_s = 0;
  Real e_ddot_m_s2 = 0;
  // Optional chamber pressures (absolute); has_pressures false when no sensors.
  bool has_pressures = false;
  Real pa_pa = 0;
  Real pb_pa = 0;
};

// A control law is any type with
//   void reset();                               // forget internal state (integrators, ...)
//   Real update(const ControlInput<Real>& in);  // one tick, returns u in [-1, 1]
template <typename Law, typename Real>
concept ControlLaw = requires(Law law, const ControlInput<Real>& in) {
  law.reset();
  { law.update(in) } -> std::convertible_to<Real>;
};

}  // namespace servopneu::fw
