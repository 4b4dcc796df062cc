#pragma once
// Pressure dynamics of one cylinder chamber, polytropic (Richer & Hurmuzlu 2000, ASME JDSMC
// 122(3)) or isothermal (the thesis's eqs. 3.6-3.7, all coefficients 1):
//   dp/dt = R*T/V * (alpha_in*mdot_in - alpha_out*mdot_out) - alpha*p*dV/dt / V
#include "plant/axis_params.hpp"

namespace servopneu::plant {

// Lowest absolute pressure the model lets a chamber reach: a near-vacuum, so that pressures
// stay positive whatever the input (100 Pa).
inline constexpr double kPressureFloorPa = 100.0;

class Chamber {
 public:
  explicit Chamber(const GasParams& gas);

  // mdot_in_kg_s: sum of the flows into the chamber, mdot_out_kg_s: sum of the flows out
  // (both >= 0; they run through different valve paths at the same time).
  double pressure_rate_pa_s(double p_pa, double volume_m3, double volume_rate_m3_s,
                            double mdot_in_kg_s, double mdot_out_kg_s) const {
    return (rt_ * (alpha_in_ * mdot_in_kg_s - alpha_out_ * mdot_out_kg_s) -
            alpha_ * p_pa * volume_rate_m3_s) /
           volume_m3;
  }
  // -d(dp/dt)/dp of a chamber whose net inflow changes by d_net_in_dp with its own pressure,
  // clamped at 0: the stiffness the fast integrator treats exactly. The larger alpha bounds
  // the flow term from above whatever the flow direction.
  double pressure_relaxation_per_s(double volume_m3, double volume_rate_m3_s,
                                   double d_net_in_dp_kg_s_pa) const {
    const double alpha_flow = alpha_in_ > alpha_out_ ? alpha_in_ : alpha_out_;
    const double rate =
        (-rt_ * alpha_flow * d_net_in_dp_kg_s_pa + alpha_ * volume_rate_m3_s) / volume_m3;
    return rate > 0.0 ? rate : 0.0;
  }
  // Air mass of a chamber at p and V (ideal gas at the model temperature).
  double mass_kg(double p_pa, double volume_m3) const { return p_pa * volume_m3 / rt_; }
  // Exponent of p*V^n = const for a closed chamber.
  double polytropic_exponent() const { return alpha_; }

 private:
  double rt_;
  double alpha_in_;
  double alpha_out_;
  double alpha_;
};

}  // namespace servopneu::plant
