#pragma once
// What every demand generator gives at a time t: the demanded position and its first two
// derivatives (the feed-forward terms of the laws), and the limits a move respects.
namespace servopneu::fw::motion {

template <typename Real = float>
struct Demand {
  Real y_m = 0;
  Real v_m_s = 0;
  Real a_m_s2 = 0;
};

// Defaults: a pneumatic axis of the dsnu25 class (docs/twin.md) reaches 0.5 m/s and
// tens of m/s^2 open loop; a positioning profile stays well inside that.
template <typename Real = float>
struct MotionLimits {
  Real v_max_m_s = Real(0.3);
  Real a_max_m_s2 = Real(3);
  Real j_max_m_s3 = Real(100);
};

}  // namespace servopneu::fw::motion
