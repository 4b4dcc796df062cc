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

double Friction::stribeck_n(double v_m_s) const {
  const double s = v_m_s * inv_stribeck_m_per_s_;
  return coulomb_n_ + (static_n_ - coulomb_n_) * std::exp(-s * s);
}

double Friction::bristle_relaxation_per_s(double v_m_s) const {
  if (model_ != FrictionModel::lugre) return 0.0;
  return sigma0_ * std::abs(v_m_s) / std::max(stribeck_n(v_m_s), 1e-9);
}

FrictionForce Friction::evaluate(double v_m_s, double bristle_z_m, double applied_n) const {
  FrictionForce out;
  switch (model_) {
    case FrictionModel::none:
      break;
    case FrictionModel::lugre: {
      out.bristle_rate_m_s = v_m_s - bristle_relaxation_per_s(v_m_s) * bristle_z_m;
      out.force_n =
          sigma0_ * bristle_z_m + sigma1_ * out.bristle_rate_m_s + viscous_n_s_per_m_ * v_m_s;
      break;
    }
    case FrictionModel::karnopp: {
      if (std::abs(v_m_s) < stick_band_m_per_s_) {
        // Stuck: friction holds the applied force up to F_s and damps the creep.
        out.force_n =
            std::clamp(applied_n + stick_damping_n_s_per_m_ * v_m_s, -static_n_, static_n_);
      } else {
        out.force_n = std::copysign(stribeck_n(v_m_s), v_m_s) + viscous_n_s_per_m_ * v_m_s;
      }
      break;
    }
  }
  return out;
}

}  // namespace servopneu::plant
