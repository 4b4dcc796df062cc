#pragma once
// What every estimator returns each tick: position, velocity and acceleration of the
// piston, reconstructed from a quantized position measurement.
namespace servopneu::fw::estimation {

template <typename Real = float>
struct Estimate {
  Real y_m = 0;
  Real v_m_s = 0;
  Real a_m_s2 = 0;
};

}  // namespace servopneu::fw::estimation
