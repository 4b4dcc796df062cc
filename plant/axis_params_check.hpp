#pragma once
// Physical validity of a parameter set: what the model cannot integrate (a zero mass, a rod
// as wide as the bore, a supply below the atmosphere). AxisModel's constructor refuses such
// a set with std::invalid_argument carrying this text.
#include <string>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

// Empty when the set is usable, otherwise the first problem found, naming the field.
std::string axis_params_error(const AxisParams& params);

}  // namespace servopneu::plant
