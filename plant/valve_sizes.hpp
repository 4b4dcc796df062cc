#pragma once
// The Festo MPYE-5 sizes (docs/twin.md, "Proportional valve sizes"):
// standard nominal flow (6 -> 5 bar gauge) and the sonic conductance C_max derived from it
// at b = 0.25.
#include <span>
#include <string>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

struct ProportionalValveSize {
  const char* name;
  double nominal_flow_l_per_min;
  double sonic_conductance_max_m3_per_s_pa;
};

std::span<const ProportionalValveSize> proportional_valve_sizes();

// Sets valve.size and valve.sonic_conductance_max_m3_per_s_pa from the table (the critical
// ratio becomes the table's b = 0.25). Returns false, leaving valve unchanged, for an
// unknown name. The model itself uses sonic_conductance_max_m3_per_s_pa as given.
bool select_proportional_valve_size(const std::string& name, ProportionalValveParams& valve);

}  // namespace servopneu::plant
