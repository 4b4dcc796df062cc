#include "plant/chamber.hpp"

namespace servopneu::plant {

Chamber::Chamber(const GasParams& gas)
    : rt_(kGasConstantJPerKgK * gas.temperature_k),
      alpha_in_(gas.model == ThermoModel::isothermal ? 1.0 : gas.alpha_in),
      alpha_out_(gas.model == ThermoModel::isothermal ? 1.0 : gas.alpha_out),
      alpha_(gas.model == ThermoModel::isothermal ? 1.0 : gas.alpha) {}

}  // namespace servopneu::plant
