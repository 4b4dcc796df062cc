#pragma once
// Seal friction: LuGre (Canudas de Wit, Olsson, Astrom, Lischinsky 1995, IEEE TAC 40(3)),
// Karnopp's stick band (Karnopp 1985, ASME JDSMC 107) or none. The force returned opposes
// motion: it enters the piston equation as -F_f.
#include <algorithm>
#include <cmath>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

// The Karnopp phase a fixed-step integrator holds for all stages of one step (the friction
// jumps between the phases; stages on both sides of a jump would average it away).
enum class KarnoppPhase { by_velocity, stick, slip_positive, slip_negative };

struct FrictionForce {
  double force_n = 0.0;           // F_f
  double bristle_rate_m_s = 0.0;  // dz/dt (LuGre), 0 otherwise
};

class Friction {
 public:
  Friction(const FrictionParams& params, double moving_mass_kg);

  // Stribeck curve g(v) = F_c + (F_s - F_c)*exp(-(v/v_s)^2).
  double stribeck_n(double v_m_s) const {
    const double s = v_m_s * inv_stribeck_m_per_s_;
    const double s2 = s * s;
    // A stuck piston (|v| < 1e-3 v_s): exp(-s^2) = 1 - s^2 within 5e-13. Beyond 6 v_s the
    // exponential is below 2e-16 of F_s - F_c.
    if (s2 < 1e-6) return static_n_ - (static_n_ - coulomb_n_) * s2;
    return s2 > 36.0 ? coulomb_n_ : coulomb_n_ + (static_n_ - coulomb_n_) * std::exp(-s2);
  }
  // applied_n: every other force on the piston, which the Karnopp stick phase balances.
  FrictionForce evaluate(double v_m_s, double bristle_z_m, double applied_n,
                         KarnoppPhase phase = KarnoppPhase::by_velocity) const {
    FrictionForce out;
    switch (model_) {
      case FrictionModel::none:
        break;
      case FrictionModel::lugre:
        out.bristle_rate_m_s = v_m_s - bristle_relaxation_per_s(v_m_s) * bristle_z_m;
        out.force_n =
            sigma0_ * bristle_z_m + sigma1_ * out.bristle_rate_m_s + viscous_n_s_per_m_ * v_m_s;
        break;
      case FrictionModel::karnopp:
        if (phase == KarnoppPhase::by_velocity) phase = karnopp_phase(v_m_s);
        if (phase == KarnoppPhase::stick) {
          // Stuck: friction holds the applied force up to F_s and damps the creep.
          out.force_n =
              std::clamp(applied_n + stick_damping_n_s_per_m_ * v_m_s, -static_n_, static_n_);
        } else {
          const double direction = phase == KarnoppPhase::slip_positive ? 1.0 : -1.0;
          out.force_n = direction * stribeck_n(v_m_s) + viscous_n_s_per_m_ * v_m_s;
        }
        break;
    }
    return out;
  }
  KarnoppPhase karnopp_phase(double v_m_s) const {
    if (std::abs(v_m_s) < stick_band_m_per_s_) return KarnoppPhase::stick;
    return v_m_s > 0.0 ? KarnoppPhase::slip_positive : KarnoppPhase::slip_negative;
  }
  double karnopp_stick_band_m_per_s() const { return stick_band_m_per_s_; }
  // sigma_0*|v|/g(v): the rate at which the LuGre bristle relaxes to its steady state,
  // the stiff part of the model (1/s).
  double bristle_relaxation_per_s(double v_m_s) const {
    if (model_ != FrictionModel::lugre) return 0.0;
    return sigma0_ * std::abs(v_m_s) / stribeck_n(v_m_s);
  }

  FrictionModel model() const { return model_; }
  double bristle_damping_n_s_per_m() const { return sigma1_; }

 private:
  FrictionModel model_;
  double static_n_;
  double coulomb_n_;
  double viscous_n_s_per_m_;
  double inv_stribeck_m_per_s_;
  double sigma0_;
  double sigma1_;
  double stick_band_m_per_s_;
  double stick_damping_n_s_per_m_;  // M / tau_stick
};

}  // namespace servopneu::plant
