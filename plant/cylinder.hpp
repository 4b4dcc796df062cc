#pragma once
// Cylinder geometry (single-rod or rodless) and its stiff, damped end stops.
#include <algorithm>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

// Smallest chamber volume the model uses, so that an end-stop penetration deeper than the
// dead volume allows can never divide by zero (0.01 cm^3).
inline constexpr double kMinChamberVolumeM3 = 1e-8;

class Cylinder {
 public:
  explicit Cylinder(const CylinderParams& params);

  double area_a_m2() const { return area_a_m2_; }
  double area_b_m2() const { return area_b_m2_; }
  double stroke_m() const { return stroke_m_; }
  double volume_a_m3(double x_m) const {
    return std::max(dead_a_m3_ + area_a_m2_ * x_m, kMinChamberVolumeM3);
  }
  double volume_b_m3(double x_m) const {
    return std::max(dead_b_m3_ + area_b_m2_ * (stroke_m_ - x_m), kMinChamberVolumeM3);
  }
  // Contact force of the end stops: a spring-damper that only pushes, active below x = 0
  // and above x = stroke.
  double end_stop_force_n(double x_m, double v_m_s) const {
    const double depth_m = x_m < 0.0 ? -x_m : x_m - stroke_m_;
    if (depth_m <= 0.0) return 0.0;
    const double damping = stop_damping_n_s_per_m_ * std::min(depth_m * inv_damping_depth_m_, 1.0);
    // Positive pushes towards the rod end. A contact can push the piston back but never
    // pull it (no sticking to the stop).
    if (x_m < 0.0) return std::max(stop_stiffness_n_per_m_ * depth_m - damping * v_m_s, 0.0);
    return std::min(-stop_stiffness_n_per_m_ * depth_m - damping * v_m_s, 0.0);
  }
  // Stiffness and damping seen while in contact (for step-size reasoning and tests).
  double end_stop_stiffness_n_per_m() const { return stop_stiffness_n_per_m_; }
  double end_stop_damping_n_s_per_m() const { return stop_damping_n_s_per_m_; }

 private:
  double area_a_m2_;
  double area_b_m2_;
  double stroke_m_;
  double dead_a_m3_;
  double dead_b_m3_;
  double stop_stiffness_n_per_m_;
  double stop_damping_n_s_per_m_;
  double inv_damping_depth_m_;
};

}  // namespace servopneu::plant
