#include "plant/valve_sizes.hpp"

namespace servopneu::plant {

namespace {
// Festo MPYE datasheet flows; C_max from q_n = C * p_1 * phi(r), p_1 = 7.013e5 Pa, r = 6.013/7.013,
// b = 0.25 (cross-checked against Abed & Daher 2025's M5 fit, C = 4.5e-9, b = 0.21).
constexpr ProportionalValveSize kSizes[] = {
    {"MPYE-5-M5", 100.0, 4.0e-9},      {"MPYE-5-1/8-LF", 350.0, 1.4e-8},
    {"MPYE-5-1/8-HF", 700.0, 2.83e-8}, {"MPYE-5-1/4", 1400.0, 5.7e-8},
    {"MPYE-5-3/8", 2000.0, 8.1e-8},
};
constexpr double kTableCriticalRatio = 0.25;
}  // namespace

std::span<const ProportionalValveSize> proportional_valve_sizes() {
  return kSizes;
}

bool select_proportional_valve_size(const std::string& name, ProportionalValveParams& valve) {
  for (const auto& size : kSizes) {
    if (name == size.name) {
      valve.size = size.name;
      valve.sonic_conductance_max_m3_per_s_pa = size.sonic_conductance_max_m3_per_s_pa;
      valve.critical_ratio = kTableCriticalRatio;
      return true;
    }
  }
  return false;
}

}  // namespace servopneu::plant
