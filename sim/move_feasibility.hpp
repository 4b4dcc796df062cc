#pragma once
// Whether a closed-loop move can be made by any controller at all, from the force balance of
// the twin's own parameters (supply, piston areas, load, seal friction). A label for the
// sweep's statistics, never an input to the unit: it reads the twin's truth, as a judge of
// the point, not as the controller's knowledge.
//
// The chambers give at most p_gauge * A_a towards +x (chamber A at supply, B at atmosphere)
// and p_gauge * A_b towards -x. The load pushes with F_load(x) = -(m g sin(inclination) +
// preload + k (x - x_rest)) (towards +x positive, plant/load.hpp). A move in direction d
// (the sign of target - start) slides against Coulomb friction F_c, so it needs
//   d * (-F_load(x)) + F_c <= p_gauge * A_d     for every x on the path;
// -F_load grows with x, so the target is the worst point of the path. A move no longer
// than the seal's pre-sliding swing (2 F_s / sigma_0 with LuGre friction) plus the settling
// band may be made without sliding, so this bound is not applied to it. A piston at rest on
// the target is held if the load is within the chambers' force plus static friction:
//   -p_gauge A_b - F_s <= -F_load(x_target) <= p_gauge A_a + F_s.
// A point that fails either bound is infeasible: the supply cannot bring the piston there
// (it stalls short with the driving chamber at supply pressure) or cannot keep it there.
// The bounds are the ideal ones (chambers exactly at supply and at atmosphere, which the
// valve reaches only in infinite time), so no feasible point is ever called infeasible.
#include <string>

#include "sim/scenario.hpp"

namespace servopneu::sim {

struct MoveFeasibility {
  bool feasible = true;
  double needed_n = 0;     // force the chambers must give in the move's direction at the target
  double available_n = 0;  // the most they give in that direction
  std::string reason;      // empty when feasible
};

// For closed-loop scenarios with a demand from -> to (a step or a profile); any other
// scenario is feasible (nothing to judge).
MoveFeasibility move_feasibility(const Scenario& scenario);

}  // namespace servopneu::sim
