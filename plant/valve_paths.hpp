#pragma once
// The four flow paths of a 5/3 valve or of four 2/2 valves, as sonic conductances.

namespace servopneu::plant {

struct ValvePathConductances {
  double supply_to_a_m3_per_s_pa = 0.0;
  double a_to_exhaust_m3_per_s_pa = 0.0;
  double supply_to_b_m3_per_s_pa = 0.0;
  double b_to_exhaust_m3_per_s_pa = 0.0;
};

}  // namespace servopneu::plant
