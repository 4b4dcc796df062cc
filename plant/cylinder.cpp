#include "plant/cylinder.hpp"

#include <algorithm>
#include <numbers>

namespace servopneu::plant {

Cylinder::Cylinder(const CylinderParams& params)
    : area_a_m2_(std::numbers::pi * params.bore_m * params.bore_m / 4.0),
      area_b_m2_(params.kind == CylinderKind::rodless
                     ? area_a_m2_
                     : std::numbers::pi *
                           (params.bore_m * params.bore_m - params.rod_m * params.rod_m) / 4.0),
      stroke_m_(params.stroke_m),
      dead_a_m3_(params.dead_volume_a_m3),
      dead_b_m3_(params.dead_volume_b_m3),
      stop_stiffness_n_per_m_(params.end_stop_stiffness_n_per_m),
      stop_damping_n_s_per_m_(params.end_stop_damping_n_s_per_m) {}

double Cylinder::volume_a_m3(double x_m) const {
  return std::max(dead_a_m3_ + area_a_m2_ * x_m, kMinChamberVolumeM3);
}

double Cylinder::volume_b_m3(double x_m) const {
  return std::max(dead_b_m3_ + area_b_m2_ * (stroke_m_ - x_m), kMinChamberVolumeM3);
}

double Cylinder::end_stop_force_n(double x_m, double v_m_s) const {
  // A contact can push the piston back but never pull it (no sticking to the stop).
  if (x_m < 0.0) {
    return std::max(-stop_stiffness_n_per_m_ * x_m - stop_damping_n_s_per_m_ * v_m_s, 0.0);
  }
  if (x_m > stroke_m_) {
    return std::min(-stop_stiffness_n_per_m_ * (x_m - stroke_m_) - stop_damping_n_s_per_m_ * v_m_s,
                    0.0);
  }
  return 0.0;
}

}  // namespace servopneu::plant
