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

void OrificeFlow::nozzle_flow_and_slope(double r, double& phi, double& slope) {
  // dPsi/dr = k/(k-1) * (2/k * r^(2/k-1) - (k+1)/k * r^(1/k)) / (2*Psi)
  const double psi = nozzle_flow_function(r);
  phi = psi / nozzle_choked_flow_function();
  if (psi <= 0.0) {
    slope = 0.0;
    return;
  }
  const double d = kKappa / (kKappa - 1.0) *
                   (2.0 / kKappa * std::pow(r, 2.0 / kKappa - 1.0) -
                    (kKappa + 1.0) / kKappa * std::pow(r, 1.0 / kKappa));
  slope = d / (2.0 * psi) / nozzle_choked_flow_function();
}

}  // namespace servopneu::plant
