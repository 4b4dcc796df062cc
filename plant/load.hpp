#pragma once
// Forces of the load on the piston: gravity on the inclined axis, the spring with preload,
// external viscous damping and the piecewise-linear external force profile F_ext(t).
#include <utility>
#include <vector>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

class Load {
 public:
  Load(const LoadParams& params, double moving_mass_kg);

  // -M*g*sin(theta): negative (towards the cap) when the rod points up.
  double gravity_n() const { return gravity_n_; }
  // -(preload + k*(x - x_rest)): a compression spring that pushes the piston towards x = 0.
  double spring_n(double x_m) const {
    return -(preload_n_ + spring_n_per_m_ * (x_m - rest_position_m_));
  }
  double damping_n(double v_m_s) const { return -damping_n_s_per_m_ * v_m_s; }
  // Linear between the profile's points, held constant before the first and after the last.
  double external_n(double t_s) const { return profile_.empty() ? 0.0 : interpolate(t_s); }
  // All the load forces at once.
  double total_n(double t_s, double x_m, double v_m_s) const {
    return gravity_n_ + spring_n(x_m) + damping_n(v_m_s) + external_n(t_s);
  }

 private:
  double interpolate(double t_s) const;

  double gravity_n_;
  double spring_n_per_m_;
  double preload_n_;
  double rest_position_m_;
  double damping_n_s_per_m_;
  std::vector<std::pair<double, double>> profile_;  // sorted by time
};

}  // namespace servopneu::plant
