#include "plant/orifice_flow.hpp"

#include <algorithm>
#include <cmath>

namespace servopneu::plant {

namespace {
constexpr double kKappa = kAirIsentropicExponent;

double nozzle_flow_function(double r) {
  // Psi(r) = sqrt(k/(k-1) * (r^(2/k) - r^((k+1)/k))), eq. 3.11.
  const double value =
      kKappa / (kKappa - 1.0) * (std::pow(r, 2.0 / kKappa) - std::pow(r, (kKappa + 1.0) / kKappa));
  return std::sqrt(std::max(value, 0.0));
}
}  // namespace

double nozzle_choked_flow_function() {
  static const double psi_max =
      std::pow(2.0 / (kKappa + 1.0), 1.0 / (kKappa - 1.0)) * std::sqrt(kKappa / (kKappa + 1.0));
  return psi_max;
}

OrificeFlow::OrificeFlow(const OrificeFlowParams& params)
    : model_(params.model),
      critical_ratio_(params.model == FlowModel::nozzle ? kNozzleCriticalRatio
                                                        : params.critical_ratio),
      laminar_ratio_(std::clamp(params.laminar_ratio, 0.9, 1.0 - 1e-9)),
      flow_at_laminar_ratio_(0.0),
      laminar_slope_(0.0),
      inv_subsonic_span_(1.0 / (1.0 - critical_ratio_)),
      density_factor_(kIso6358ReferenceDensityKgPerM3 *
                      std::sqrt(kIso6358ReferenceTemperatureK / params.temperature_k)) {
  flow_at_laminar_ratio_ = subsonic_flow(laminar_ratio_);
  laminar_slope_ = flow_at_laminar_ratio_ / (1.0 - laminar_ratio_);
}

double OrificeFlow::nozzle_subsonic_flow(double r) {
  return nozzle_flow_function(r) / nozzle_choked_flow_function();
}

double OrificeFlow::normalized_flow_slope(double r) const {
  if (r > laminar_ratio_) return -flow_at_laminar_ratio_ / (1.0 - laminar_ratio_);
  if (r <= critical_ratio_) return 0.0;
  if (model_ == FlowModel::nozzle) {
    // dPsi/dr = k/(k-1) * (2/k * r^(2/k-1) - (k+1)/k * r^(1/k)) / (2*Psi)
    const double psi = nozzle_flow_function(r);
    if (psi <= 0.0) return 0.0;
    const double d = kKappa / (kKappa - 1.0) *
                     (2.0 / kKappa * std::pow(r, 2.0 / kKappa - 1.0) -
                      (kKappa + 1.0) / kKappa * std::pow(r, 1.0 / kKappa));
    return d / (2.0 * psi) / nozzle_choked_flow_function();
  }
  const double s = (r - critical_ratio_) / (1.0 - critical_ratio_);
  const double phi = std::sqrt(std::max(1.0 - s * s, 1e-300));
  return -s / (phi * (1.0 - critical_ratio_));
}

OrificeFlow::FlowWithSlopes OrificeFlow::mass_flow_with_slopes(double c_m3_per_s_pa, double p1_pa,
                                                               double p2_pa) const {
  FlowWithSlopes f;
  if (c_m3_per_s_pa <= 0.0) return f;
  const bool forward = p1_pa >= p2_pa;
  const double p_up = forward ? p1_pa : p2_pa;
  const double p_down = forward ? p2_pa : p1_pa;
  if (p_up <= 0.0) return f;
  const double k = c_m3_per_s_pa * density_factor_;
  const double r = p_down / p_up;
  const double phi = normalized_flow(r);
  const double slope = normalized_flow_slope(r);
  // mdot = k*p_up*phi(p_down/p_up)
  const double d_up = k * (phi - r * slope);
  const double d_down = k * slope;
  if (forward) {
    f = FlowWithSlopes{k * p_up * phi, d_up, d_down};
  } else {
    f = FlowWithSlopes{-k * p_up * phi, -d_down, -d_up};
  }
  return f;
}

}  // namespace servopneu::plant
