#include "sim/move_feasibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "plant/cylinder.hpp"

namespace servopneu::sim {

namespace {

std::string newtons(double f_n) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.0f N", f_n);
  return buffer;
}

}  // namespace

MoveFeasibility move_feasibility(const Scenario& scenario) {
  MoveFeasibility out;
  if (!scenario.closed_loop || scenario.demand.kind == DemandKind::sine ||
      scenario.demand.kind == DemandKind::sequence)
    return out;
  const plant::AxisParams& a = scenario.axis;
  const plant::Cylinder cylinder(a.cylinder);  // the twin's own piston areas
  const double area_a_m2 = cylinder.area_a_m2();
  const double area_b_m2 = cylinder.area_b_m2();
  const double p_gauge_pa = a.gas.supply_pressure_pa - a.gas.atmospheric_pressure_pa;
  const double target_m = scenario.demand.to_m;
  // The force the chambers must give to balance the load at the target (towards +x).
  const double load_n = a.moving_mass_total_kg() * plant::kGravityMPerS2 *
                            std::sin(a.load.inclination_deg * std::numbers::pi / 180.0) +
                        a.load.spring_preload_n +
                        a.load.spring_n_per_m * (target_m - a.load.spring_rest_position_m);
  const double up_n = p_gauge_pa * area_a_m2;    // the most towards +x
  const double down_n = p_gauge_pa * area_b_m2;  // the most towards -x
  const bool rubs = a.friction.model != plant::FrictionModel::none;
  const double coulomb_n = rubs ? a.friction.coulomb_n : 0.0;
  const double static_n = rubs ? a.friction.static_n : 0.0;
  const double step_m = target_m - scenario.demand.from_m;
  // A move shorter than the seal's pre-sliding swing (the LuGre bristles from -F_s to +F_s)
  // plus the tolerance of the pass (the settling band) may be made without sliding at all.
  const double presliding_m = a.friction.model == plant::FrictionModel::lugre
                                  ? 2.0 * static_n / a.friction.bristle_stiffness_n_per_m
                                  : 0.0;
  const double band_m = std::max(scenario.settling_band_m, 10e-6);
  if (std::fabs(step_m) > presliding_m + band_m) {
    const double d = step_m > 0.0 ? 1.0 : -1.0;
    out.needed_n = d * load_n + coulomb_n;
    out.available_n = d > 0.0 ? up_n : down_n;
    if (out.needed_n > out.available_n) {
      out.feasible = false;
      out.reason = "the move needs " + newtons(out.needed_n) + " (load and Coulomb friction) " +
                   (d > 0.0 ? "towards +x" : "towards -x") + ", the supply gives " +
                   newtons(out.available_n);
      return out;
    }
  }
  if (load_n > up_n + static_n || -load_n > down_n + static_n) {
    out.feasible = false;
    out.reason = "the load at the target, " + newtons(std::fabs(load_n)) +
                 ", exceeds the supply's force and static friction";
  }
  return out;
}

}  // namespace servopneu::sim
