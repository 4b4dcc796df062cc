#pragma once
// One point of the piston trajectory, as the model records it at every integration substep.

namespace servopneu::plant {

struct PositionSample {
  double time_s = 0.0;
  double x_m = 0.0;
};

}  // namespace servopneu::plant
