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
      stop_damping_n_s_per_m_(params.end_stop_damping_n_s_per_m),
      inv_damping_depth_m_(1.0 / std::max(params.end_stop_damping_depth_m, 1e-9)) {}

}  // namespace servopneu::plant
