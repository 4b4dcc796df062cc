#include "plant/pressure_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace servopneu::plant {

std::uint16_t PressureSensor::code_without_noise(double p_abs_pa) {
  if (!std::isfinite(p_abs_pa)) return kPressureSensorMaxCode;
  const double code = std::round(p_abs_pa / kPressureSensorFullScalePa * kPressureSensorMaxCode);
  return static_cast<std::uint16_t>(std::clamp(code, 0.0, double{kPressureSensorMaxCode}));
}

std::uint16_t PressureSensor::code(double p_abs_pa) {
  const double noisy = noise_rms_pa_ > 0.0 ? p_abs_pa + noise_rms_pa_ * normal_(engine_) : p_abs_pa;
  return code_without_noise(noisy);
}

double PressureSensor::pressure_pa(std::uint16_t code) {
  return static_cast<double>(code) / kPressureSensorMaxCode * kPressureSensorFullScalePa;
}

}  // namespace servopneu::plant
