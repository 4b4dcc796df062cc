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
  return std::pow(2.0 / (kKappa + 1.0), 1.0 / (kKappa - 1.0)) * std::sqrt(kKappa / (kKappa + 1.0));
}

OrificeFlow::OrificeFlow(const OrificeFlowParams& params)
    : model_(params.model),
      critical_ratio_(params.model == FlowModel::nozzle ? kNozzleCriticalRatio
                                                        : params.critical_ratio),
      laminar_ratio_(std::clamp(params.laminar_ratio, 0.9, 1.0 - 1e-9)),
      flow_at_laminar_ratio_(0.0),
      density_factor_(kIso6358ReferenceDensityKgPerM3 *
                      std::sqrt(kIso6358ReferenceTemperatureK / params.temperature_k)) {
  flow_at_laminar_ratio_ = subsonic_flow(laminar_ratio_);
}

double OrificeFlow::subsonic_flow(double r) const {
  if (r <= critical_ratio_) return 1.0;
  if (model_ == FlowModel::nozzle) return nozzle_flow_function(r) / nozzle_choked_flow_function();
  const double s = (r - critical_ratio_) / (1.0 - critical_ratio_);
  return std::sqrt(std::max(1.0 - s * s, 0.0));
}

double OrificeFlow::normalized_flow(double r) const {
  // Near r = 1 both forms have an infinite slope; a straight line to zero keeps dmdot/dp
  // finite (laminar flow through a nearly balanced restriction).
  if (r > laminar_ratio_) return flow_at_laminar_ratio_ * (1.0 - r) / (1.0 - laminar_ratio_);
  return subsonic_flow(r);
}

double OrificeFlow::mass_flow_kg_s(double c_m3_per_s_pa, double p1_pa, double p2_pa) const {
  if (c_m3_per_s_pa <= 0.0) return 0.0;
  const bool forward = p1_pa >= p2_pa;
  const double p_up = forward ? p1_pa : p2_pa;
  const double p_down = forward ? p2_pa : p1_pa;
  if (p_up <= 0.0) return 0.0;
  const double flow = c_m3_per_s_pa * density_factor_ * p_up * normalized_flow(p_down / p_up);
  return forward ? flow : -flow;
}

}  // namespace servopneu::plant
