#pragma once
// A small plant for the commissioning tests: the linearized axis of
// firmware/control/pneumatic_axis_model.hpp (M a = F - friction, dF/dt = K_q u_eff - K v,
// K and K_q at the piston's position), stick-slip friction (static, Coulomb, viscous),
// the chamber pressures split from the force, a 10 um encoder, and the installation faults
// the movement test must find. A test fixture, not the twin: simple, exact, its truth known.
#include <cmath>

#include "firmware/commissioning/commissioning.hpp"
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::test {

struct CommissioningTestPlant {
  fw::control::PneumaticAxisModel<double> truth{};  // mass, overlap, friction_n = Coulomb
  double static_friction_n = 25.0;
  double viscous_n_s_per_m = 20.0;
  double resolution_m = 10e-6;
  bool has_pressures = true;
  bool tubing_swapped = false;
  bool sensor_reversed = false;
  bool valve_disconnected = false;
  bool supply_missing = false;

  double x_m = 0.1;
  double v_m_s = 0.0;
  double force_n = 0.0;   // pneumatic force beyond the rest balance
  double drain_pa = 0.0;  // both chambers' loss without supply
  double t_s = 0.0;
  double power_up_x_m = 0.1;
  double min_x_m = 1e9, max_x_m = -1e9;

  void power_up(double x) {
    x_m = power_up_x_m = x;
    min_x_m = max_x_m = x;
  }

  double area_a() const { return 3.14159265358979 * truth.bore_m * truth.bore_m / 4; }
  double area_b() const { return area_a() - 3.14159265358979 * truth.rod_m * truth.rod_m / 4; }

  fw::commissioning::CommissioningInput<double> read() const {
    fw::commissioning::CommissioningInput<double> in;
    in.time_us = static_cast<std::uint32_t>(std::llround(t_s * 1e6));
    const double x = sensor_reversed ? 2 * power_up_x_m - x_m : x_m;
    in.position_m = std::floor(x / resolution_m) * resolution_m;
    in.has_pressures = has_pressures;
    const double mean_pa = (truth.supply_pa + truth.atmospheric_pa) / 2;
    // A force split evenly over the two chambers (what matters is the force they make).
    in.pa_pa = mean_pa + force_n / (2 * area_a()) - drain_pa;
    in.pb_pa = mean_pa - force_n / (2 * area_b()) - drain_pa;
    return in;
  }

  void step(double u, double dt_s = 0.002) {
    const int n = 20;
    const double h = dt_s / n;
    double u_eff = 0;
    const double ov = truth.valve_overlap;
    if (!valve_disconnected && std::fabs(u) > ov)
      u_eff = (u > 0 ? 1 : -1) * (std::fmin(std::fabs(u), 1.0) - ov) / (1 - ov);
    if (tubing_swapped) u_eff = -u_eff;
    for (int i = 0; i < n; ++i) {
      const auto op = fw::control::operating_point(truth, x_m);
      if (supply_missing) {
        drain_pa += std::fabs(u_eff) * 20e5 * h;  // both sides exhaust, nothing fills
      } else {
        force_n += op.force_rate_n_per_s * u_eff * h;
      }
      force_n -= op.stiffness_n_per_m * v_m_s * h;
      if (std::fabs(v_m_s) < 1e-6 && std::fabs(force_n) <= static_friction_n) {
        v_m_s = 0;  // stuck
      } else {
        const double dir = v_m_s != 0 ? (v_m_s > 0 ? 1.0 : -1.0) : (force_n > 0 ? 1.0 : -1.0);
        const double friction = truth.friction_n * dir + viscous_n_s_per_m * v_m_s;
        const double v_next = v_m_s + (force_n - friction) / truth.moving_mass_kg * h;
        // Coulomb friction stops the piston rather than reversing it.
        v_m_s = (v_next * dir < 0) ? 0.0 : v_next;
      }
      x_m += v_m_s * h;
    }
    t_s += dt_s;
    min_x_m = std::fmin(min_x_m, x_m);
    max_x_m = std::fmax(max_x_m, x_m);
  }
};

}  // namespace servopneu::test
