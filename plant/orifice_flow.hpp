#pragma once
// Mass flow of compressed air through one restriction, either by ISO 6358 (sonic
// conductance C, critical ratio b) or by the thesis's nozzle form (St Venant-Wantzel with the
// flow function Psi, critical ratio 0.528, eqs. 3.11-3.12). Both directions: the flow runs
// from the higher to the lower pressure, the sign tells which way.
#include <algorithm>
#include <cmath>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

struct OrificeFlowParams {
  FlowModel model = FlowModel::iso6358;
  double critical_ratio = 0.25;             // ISO 6358 b (the nozzle form uses its own 0.528)
  double laminar_ratio = 0.999;             // above this pressure ratio the flow is linear in dp
  double temperature_k = kAirTemperatureK;  // upstream temperature
};

class OrificeFlow {
 public:
  explicit OrificeFlow(const OrificeFlowParams& params);

  // Flow function normalized to 1 when choked, for a pressure ratio r = p_down/p_up in 0..1.
  double normalized_flow(double r) const {
    // Near r = 1 both forms have an infinite slope; a straight line to zero keeps dmdot/dp
    // finite (laminar flow through a nearly balanced restriction).
    if (r > laminar_ratio_) return laminar_slope_ * (1.0 - r);
    return subsonic_flow(r);
  }
  // Mass flow from port 1 to port 2 in kg/s (negative: from 2 to 1) through a restriction of
  // sonic conductance c_m3_per_s_pa. The nozzle form takes the same C as its choked capacity,
  // mu*A = C*rho_0*sqrt(R*T_0/2)/Psi_max, so both models agree when choked.
  double mass_flow_kg_s(double c_m3_per_s_pa, double p1_pa, double p2_pa) const {
    if (c_m3_per_s_pa <= 0.0) return 0.0;
    const bool forward = p1_pa >= p2_pa;
    const double p_up = forward ? p1_pa : p2_pa;
    const double p_down = forward ? p2_pa : p1_pa;
    if (p_up <= 0.0) return 0.0;
    const double flow = c_m3_per_s_pa * density_factor_ * p_up * normalized_flow(p_down / p_up);
    return forward ? flow : -flow;
  }

  struct FlowWithSlopes {
    double mdot_kg_s = 0.0;
    double d_dp1_kg_s_pa = 0.0;  // d(mdot)/d(p1)
    double d_dp2_kg_s_pa = 0.0;  // d(mdot)/d(p2)
  };
  // The flow and its partial derivatives (for the integrator's stiffness estimate).
  FlowWithSlopes mass_flow_with_slopes(double c_m3_per_s_pa, double p1_pa, double p2_pa) const {
    FlowWithSlopes f;
    if (c_m3_per_s_pa <= 0.0) return f;
    const bool forward = p1_pa >= p2_pa;
    const double p_up = forward ? p1_pa : p2_pa;
    const double p_down = forward ? p2_pa : p1_pa;
    if (p_up <= 0.0) return f;
    const double k = c_m3_per_s_pa * density_factor_;
    const double r = p_down / p_up;
    double phi = 0.0, slope = 0.0;
    flow_and_slope(r, phi, slope);
    // mdot = k*p_up*phi(p_down/p_up)
    const double d_up = k * (phi - r * slope);
    const double d_down = k * slope;
    if (forward) return FlowWithSlopes{k * p_up * phi, d_up, d_down};
    return FlowWithSlopes{-k * p_up * phi, -d_down, -d_up};
  }
  // d(normalized_flow)/dr.
  double normalized_flow_slope(double r) const {
    double phi = 0.0, slope = 0.0;
    flow_and_slope(r, phi, slope);
    return slope;
  }

 private:
  void flow_and_slope(double r, double& phi, double& slope) const {
    if (r > laminar_ratio_) {
      phi = laminar_slope_ * (1.0 - r);
      slope = -laminar_slope_;
    } else if (r <= critical_ratio_) {
      phi = 1.0;
      slope = 0.0;
    } else if (model_ == FlowModel::nozzle) {
      nozzle_flow_and_slope(r, phi, slope);
    } else {
      const double s = (r - critical_ratio_) * inv_subsonic_span_;
      phi = std::sqrt(std::max(1.0 - s * s, 1e-300));
      slope = -s * inv_subsonic_span_ / phi;
    }
  }
  static void nozzle_flow_and_slope(double r, double& phi, double& slope);
  double subsonic_flow(double r) const {
    if (r <= critical_ratio_) return 1.0;
    if (model_ == FlowModel::nozzle) return nozzle_subsonic_flow(r);
    const double s = (r - critical_ratio_) * inv_subsonic_span_;
    return std::sqrt(std::max(1.0 - s * s, 0.0));
  }
  static double nozzle_subsonic_flow(double r);  // Psi(r)/Psi_max

  FlowModel model_;
  double critical_ratio_;
  double laminar_ratio_;
  double flow_at_laminar_ratio_;
  double laminar_slope_;      // phi(r_l)/(1 - r_l)
  double inv_subsonic_span_;  // 1/(1 - b)
  double density_factor_;     // rho_0 * sqrt(T_0 / T_up)
};

// Psi_max of the nozzle form: (2/(k+1))^(1/(k-1)) * sqrt(k/(k+1)), 0.4842 for air.
double nozzle_choked_flow_function();
inline constexpr double kNozzleCriticalRatio = 0.528;  // (2/(k+1))^(k/(k-1)), k = 1.4
inline constexpr double kAirIsentropicExponent = 1.4;

}  // namespace servopneu::plant
