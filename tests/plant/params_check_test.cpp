// Parameter sets the model cannot integrate are refused with a message naming the field.
#include "plant/axis_params_check.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "plant_test_support.hpp"

namespace servopneu::plant {
namespace {

TEST(ParamsCheck, PresetsAreValid) {
  for (const auto& name : axis_preset_names()) {
    EXPECT_EQ(axis_params_error(test::preset(name)), "") << name;
  }
}

TEST(ParamsCheck, NonsenseIsRefusedByTheModel) {
  AxisParams p = test::preset("dsnu25");
  p.cylinder.rod_m = p.cylinder.bore_m;
  EXPECT_NE(axis_params_error(p).find("rod_m"), std::string::npos);
  EXPECT_THROW(AxisModel{p}, std::invalid_argument);

  p = test::preset("dsnu25");
  p.gas.supply_pressure_pa = 0.5e5;
  EXPECT_NE(axis_params_error(p).find("supply"), std::string::npos);

  p = test::preset("dsnu25");
  p.cylinder.moving_mass_kg = 0.0;
  EXPECT_THROW(AxisModel{p}, std::invalid_argument);

  p = test::preset("dgpl25");
  p.cylinder.rod_m = 0.0;  // rodless: the rod is ignored
  EXPECT_EQ(axis_params_error(p), "");
}

}  // namespace
}  // namespace servopneu::plant
