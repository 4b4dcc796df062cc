#pragma once
// Proportional 5/3 closed-centre valve (Festo MPYE class): command in volts, a second-order
// spool with limited travel, and the path conductances as a function of the spool.
#include <algorithm>
#include <cmath>

#include "plant/axis_params.hpp"
#include "plant/valve_paths.hpp"

namespace servopneu::plant {

class ProportionalValve {
 public:
  explicit ProportionalValve(const ProportionalValveParams& params);

  // u_n = (u - 5)/5 with u clamped to 0..10 V.
  static double normalized_command(double volts);
  // Spool acceleration of y'' = w_n^2*(u_n - y) - 2*zeta*w_n*y' (1/s^2).
  double spool_acceleration_per_s2(double spool, double spool_rate_per_s, double u_n) const {
    return omega2_ * (u_n - spool) - two_zeta_omega_ * spool_rate_per_s;
  }
  // y > 0: supply -> A and B -> exhaust open; y < 0: supply -> B and A -> exhaust.
  // Each open path C(y) = C_max * f(|y|), f linear beyond the overlap; every path also
  // carries the centre leakage.
  ValvePathConductances conductances(double spool) const {
    const double open = leakage_ + c_max_ * opening_fraction(spool);
    ValvePathConductances c{leakage_, leakage_, leakage_, leakage_};
    if (spool > 0.0) {
      c.supply_to_a_m3_per_s_pa = open;
      c.b_to_exhaust_m3_per_s_pa = open;
    } else if (spool < 0.0) {
      c.supply_to_b_m3_per_s_pa = open;
      c.a_to_exhaust_m3_per_s_pa = open;
    }
    return c;
  }
  // f(|y|), 0..1
  double opening_fraction(double spool) const {
    const double travel = std::min(std::abs(spool), 1.0);
    return std::max(travel - overlap_, 0.0) / (1.0 - overlap_);
  }

 private:
  double c_max_;
  double overlap_;
  double leakage_;
  double omega2_;
  double two_zeta_omega_;
};

}  // namespace servopneu::plant
