#pragma once
// Seal friction: LuGre (Canudas de Wit, Olsson, Astrom, Lischinsky 1995, IEEE TAC 40(3)),
// Karnopp's stick band (Karnopp 1985, ASME JDSMC 107) or none. The force returned opposes
// motion: it enters the piston equation as -F_f.
#include "plant/axis_params.hpp"

namespace servopneu::plant {

struct FrictionForce {
  double force_n = 0.0;           // F_f
  double bristle_rate_m_s = 0.0;  // dz/dt (LuGre), 0 otherwise
};

class Friction {
 public:
  Friction(const FrictionParams& params, double moving_mass_kg);

  // Stribeck curve g(v) = F_c + (F_s - F_c)*exp(-(v/v_s)^2).
  double stribeck_n(double v_m_s) const;
  // applied_n: every other force on the piston, which the Karnopp stick phase balances.
  FrictionForce evaluate(double v_m_s, double bristle_z_m, double applied_n) const;
  // sigma_0*|v|/g(v): the rate at which the LuGre bristle relaxes to its steady state,
  // the stiff part of the model (1/s).
  double bristle_relaxation_per_s(double v_m_s) const;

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
