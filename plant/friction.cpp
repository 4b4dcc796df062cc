#include "plant/friction.hpp"

#include <algorithm>
#include <cmath>

namespace servopneu::plant {

Friction::Friction(const FrictionParams& params, double moving_mass_kg)
    : model_(params.model),
      static_n_(params.static_n),
      coulomb_n_(params.coulomb_n),
      viscous_n_s_per_m_(params.viscous_n_s_per_m),
      inv_stribeck_m_per_s_(1.0 / std::max(params.stribeck_m_per_s, 1e-9)),
      sigma0_(params.bristle_stiffness_n_per_m),
      // Critical damping of the bristle against the moving mass, the usual LuGre choice.
      sigma1_(params.bristle_damping_n_s_per_m > 0.0
                  ? params.bristle_damping_n_s_per_m
                  : 2.0 * std::sqrt(params.bristle_stiffness_n_per_m * moving_mass_kg)),
      stick_band_m_per_s_(params.karnopp_stick_band_m_per_s),
      stick_damping_n_s_per_m_(moving_mass_kg /
                               std::max(params.karnopp_stick_time_constant_s, 1e-6)) {}

}  // namespace servopneu::plant
