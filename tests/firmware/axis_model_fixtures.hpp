#pragma once
// Axis models the control-law tests share.
#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::test {

// The nominal dsnu25 at 4 bar gauge (5.013 bar absolute), the product grid's lowest supply.
inline fw::control::PneumaticAxisModel<float> dsnu25_at_four_bar() {
  fw::control::PneumaticAxisModel<float> m;
  m.supply_pa = 5.013e5f;
  return m;
}

}  // namespace servopneu::test
