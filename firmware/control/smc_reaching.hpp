#pragma once
// Reaching laws u_b(s): the switching law and the thesis's boundary layers (thesis 2, figs.
// 11-13; docs/control.md "Reaching law"), literally, thresholds included:
//   switching      : u_b = u_max * sign(s), sign(0) = 0
//   boundary layer : |s| < s_k : u_max * s / s_k;  otherwise u_max * sign(s)
//   modified       : |s| < s_k : u0*sign(s) + (u_max - u0) * s / s_k;  otherwise u_max*sign(s)
//   double modified: |s| < s_k1        : delta * (u0*sign(s) + (u_max - u0) * s / s_k2)
//                    s_k1 <= |s| < s_k2: u0*sign(s) + (u_max - u0) * s / s_k2
//                    |s| >= s_k2       : u_max * sign(s)
#include <cmath>
#include <cstdint>

#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

enum class ReachingKind : std::uint8_t {
  switching,
  boundary_layer,
  modified_boundary_layer,
  double_modified_boundary_layer,
};

template <typename Real = float>
struct ReachingParams {
  ReachingKind kind = ReachingKind::double_modified_boundary_layer;
  // Defaults: dsnu25 starting points found on the physics twin (docs/control.md); the
  // layers are wide because the MPYE-5-1/8-HF valve is large for a 25 mm bore.
  Real u_max = Real(0.55);   // normalized valve command at full drive, (0, 1]
  Real s_k_m = Real(0.17);   // boundary layer half-width (plain and modified)
  Real u0 = Real(0.045);     // threshold command that still moves the piston, [0, u_max)
  Real s_k1_m = Real(0.02);  // double modified: inner layer
  Real s_k2_m = Real(0.17);  // double modified: outer layer, s_k1 < s_k2
  Real delta = Real(0.66);   // double modified: inner-layer scaling, (0, 1]
};

template <typename Real>
constexpr bool valid(const ReachingParams<Real>& p) {
  if (!(p.u_max > Real(0) && p.u_max <= Real(1))) return false;
  switch (p.kind) {
    case ReachingKind::switching:
      return true;
    case ReachingKind::boundary_layer:
      return p.s_k_m > Real(0) && p.s_k_m < Real(10);
    case ReachingKind::modified_boundary_layer:
      return p.s_k_m > Real(0) && p.s_k_m < Real(10) && p.u0 >= Real(0) && p.u0 < p.u_max;
    case ReachingKind::double_modified_boundary_layer:
      return p.s_k1_m > Real(0) && p.s_k1_m < p.s_k2_m && p.s_k2_m < Real(10) && p.u0 >= Real(0) &&
             p.u0 < p.u_max && p.delta > Real(0) && p.delta <= Real(1);
  }
  return false;
}

// Half-width of the layer in which the law is not driving the valve fully to one side
// (0 for the switching law). Pulse-number modification acts only outside it.
template <typename Real>
constexpr Real boundary_layer_width_m(const ReachingParams<Real>& p) {
  switch (p.kind) {
    case ReachingKind::switching:
      return Real(0);
    case ReachingKind::boundary_layer:
    case ReachingKind::modified_boundary_layer:
      return p.s_k_m;
    case ReachingKind::double_modified_boundary_layer:
      return p.s_k2_m;
  }
  return Real(0);
}

template <typename Real>
bool inside_boundary_layer(const ReachingParams<Real>& p, Real s_m) {
  return std::fabs(s_m) < boundary_layer_width_m(p);
}

template <typename Real>
Real reaching_law(const ReachingParams<Real>& p, Real s_m) {
  const Real abs_s = std::fabs(s_m);
  const Real sg = sign(s_m);
  switch (p.kind) {
    case ReachingKind::switching:
      return p.u_max * sg;
    case ReachingKind::boundary_layer:
      return abs_s < p.s_k_m ? p.u_max * s_m / p.s_k_m : p.u_max * sg;
    case ReachingKind::modified_boundary_layer:
      return abs_s < p.s_k_m ? p.u0 * sg + (p.u_max - p.u0) * s_m / p.s_k_m : p.u_max * sg;
    case ReachingKind::double_modified_boundary_layer: {
      if (abs_s >= p.s_k2_m) return p.u_max * sg;
      const Real outer = p.u0 * sg + (p.u_max - p.u0) * s_m / p.s_k2_m;
      return abs_s < p.s_k1_m ? p.delta * outer : outer;
    }
  }
  return Real(0);
}

}  // namespace servopneu::fw::control
