// The unit is told the load the scenario states (sim/unit_setup.cpp), as it is told the
// payload: the product law's declared load (product_smc.load.*, smc_load_pressures.hpp)
// is filled from axis.spring_* and axis.inclination_deg, unless the scenario sets the rows.
#include <gtest/gtest.h>

#include "firmware/control/smc_load_pressures.hpp"
#include "sim/scenario.hpp"
#include "sim/unit_setup.hpp"

namespace servopneu::sim {
namespace {

TEST(UnitSetupLoad, TheProductLawIsToldTheScenariosSpringAndInclination) {
  const Scenario s =
      default_closed_loop_scenario({"axis.spring_n_per_m=2000", "axis.spring_rest_position_m=0.1",
                                    "axis.spring_preload_n=5", "axis.inclination_deg=90"});
  SimUnit unit;
  configure_unit(s, unit);
  const auto& load = unit.parameters().law.product_smc.load;
  EXPECT_FLOAT_EQ(load.spring_n_per_m, 2000.0f);
  EXPECT_FLOAT_EQ(load.spring_rest_position_m, 0.1f);
  EXPECT_FLOAT_EQ(load.spring_preload_n, 5.0f);
  EXPECT_FLOAT_EQ(load.inclination_deg, 90.0f);
}

TEST(UnitSetupLoad, ARowTheScenarioSetsIsWhatTheUnitIsTold) {
  const Scenario s = default_closed_loop_scenario(
      {"axis.spring_n_per_m=2000", "controller.product_smc.load.spring_rate=1000"});
  SimUnit unit;
  configure_unit(s, unit);
  EXPECT_FLOAT_EQ(unit.parameters().law.product_smc.load.spring_n_per_m, 1000.0f);
}

TEST(UnitSetupLoad, ASpringTheUnitIsToldOtherwiseIsWhatItKnows) {
  SimUnit told_another;
  configure_unit(
      default_closed_loop_scenario({"axis.spring_n_per_m=2000", "axis.spring_told_n_per_m=1000"}),
      told_another);
  EXPECT_FLOAT_EQ(told_another.parameters().law.product_smc.load.spring_n_per_m, 1000.0f);
  SimUnit told_none;
  configure_unit(
      default_closed_loop_scenario({"axis.spring_n_per_m=2000", "axis.spring_preload_n=5",
                                    "axis.spring_rest_position_m=0.1", "axis.inclination_deg=0",
                                    "axis.spring_told_n_per_m=0"}),
      told_none);
  EXPECT_FALSE(fw::control::load_declared(told_none.parameters().law.product_smc.load));
}

TEST(UnitSetupLoad, AHorizontalAxisWithoutASpringDeclaresNoLoad) {
  const Scenario s = default_closed_loop_scenario({"axis.inclination_deg=0"});
  SimUnit unit;
  configure_unit(s, unit);
  EXPECT_FALSE(fw::control::load_declared(unit.parameters().law.product_smc.load));
}

}  // namespace
}  // namespace servopneu::sim
