#include "plant/proportional_valve.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace servopneu::plant {

ProportionalValve::ProportionalValve(const ProportionalValveParams& params)
    : c_max_(params.sonic_conductance_max_m3_per_s_pa),
      overlap_(std::clamp(params.overlap, 0.0, 0.5)),
      leakage_(params.leakage_conductance_m3_per_s_pa),
      omega2_(std::pow(2.0 * std::numbers::pi * params.natural_frequency_hz, 2)),
      two_zeta_omega_(2.0 * params.damping_ratio * 2.0 * std::numbers::pi *
                      params.natural_frequency_hz) {}

double ProportionalValve::normalized_command(double volts) {
  if (!std::isfinite(volts)) return 0.0;  // a broken command line: the valve springs to centre
  return (std::clamp(volts, 0.0, 10.0) - 5.0) / 5.0;
}

}  // namespace servopneu::plant
