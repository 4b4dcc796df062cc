#pragma once
// Sine demand for tracking experiments, around the position it starts from:
//   y_d = y_start + A sin(2 pi f t),  with both derivatives in closed form.
// It starts at y_start with velocity A w: a tracking test measures the following error
// after the start transient, as the thesis's tracking figures do. The period is kept in
// whole microseconds so that the caller can reduce the time modulo the period: in float,
// sin(w t) itself would lose micrometres after minutes of run time.
#include <cmath>
#include <cstdint>

#include "firmware/motion/demand.hpp"

namespace servopneu::fw::motion {

template <typename Real = float>
struct SineConfig {
  Real amplitude_m = Real(0.01);
  Real frequency_hz = Real(0.5);
};

template <typename Real = float>
class SineDemand {
 public:
  void start(Real y_start_m, const SineConfig<Real>& cfg) {
    centre_m_ = y_start_m;
    amplitude_m_ = cfg.amplitude_m;
    const Real f = cfg.frequency_hz > Real(0) ? cfg.frequency_hz : Real(1e-6);
    period_us_ = static_cast<std::uint32_t>(std::lround(Real(1e6) / f));
    if (period_us_ == 0) period_us_ = 1;
    omega_rad_s_ = Real(2) * Real(3.14159265358979323846) / (Real(period_us_) * Real(1e-6));
  }

  std::uint32_t period_us() const { return period_us_; }

  Demand<Real> at(Real t_s) const {
    if (t_s < Real(0)) t_s = 0;
    const Real ph = omega_rad_s_ * t_s;
    const Real s = std::sin(ph), c = std::cos(ph);
    return {centre_m_ + amplitude_m_ * s, amplitude_m_ * omega_rad_s_ * c,
            -amplitude_m_ * omega_rad_s_ * omega_rad_s_ * s};
  }

 private:
  Real centre_m_ = 0, amplitude_m_ = 0, omega_rad_s_ = 0;
  std::uint32_t period_us_ = 1;
};

}  // namespace servopneu::fw::motion
