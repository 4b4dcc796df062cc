#pragma once
// Chamber pressure sensor, 0-10 bar absolute into a 12-bit ADC:
// code = round(p_abs / 10e5 * 4095), clamped to 0..4095, optional seeded noise.
#include <cstdint>
#include <random>

#include "plant/axis_params.hpp"

namespace servopneu::plant {

inline constexpr double kPressureSensorFullScalePa = 10e5;
inline constexpr std::uint16_t kPressureSensorMaxCode = 4095;

class PressureSensor {
 public:
  PressureSensor(double noise_rms_pa, unsigned seed) : noise_rms_pa_(noise_rms_pa), engine_(seed) {}
  explicit PressureSensor(const SensorParams& params)
      : PressureSensor(params.pressure_noise_pa, params.seed) {}

  std::uint16_t code(double p_abs_pa);
  static std::uint16_t code_without_noise(double p_abs_pa);
  static double pressure_pa(std::uint16_t code);  // the inverse scaling, code -> Pa abs

 private:
  double noise_rms_pa_;
  std::mt19937 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace servopneu::plant
