#include "plant/load.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace servopneu::plant {

Load::Load(const LoadParams& params, double moving_mass_kg)
    : gravity_n_(-moving_mass_kg * kGravityMPerS2 *
                 std::sin(params.inclination_deg * std::numbers::pi / 180.0)),
      spring_n_per_m_(params.spring_n_per_m),
      preload_n_(params.spring_preload_n),
      rest_position_m_(params.spring_rest_position_m),
      damping_n_s_per_m_(params.viscous_load_n_s_per_m),
      profile_(params.external_force_n) {
  std::stable_sort(profile_.begin(), profile_.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
}

double Load::interpolate(double t_s) const {
  if (t_s <= profile_.front().first) return profile_.front().second;
  if (t_s >= profile_.back().first) return profile_.back().second;
  const auto next = std::upper_bound(profile_.begin(), profile_.end(), t_s,
                                     [](double t, const auto& point) { return t < point.first; });
  const auto prev = next - 1;
  const double span_s = next->first - prev->first;
  if (span_s <= 0.0) return next->second;
  const double w = (t_s - prev->first) / span_s;
  return prev->second + w * (next->second - prev->second);
}

}  // namespace servopneu::plant
