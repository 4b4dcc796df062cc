#pragma once
// Shared set-up of the plant tests: reference axes and open-loop runs.
#include <functional>
#include <string>

#include "plant/axis_model.hpp"

namespace servopneu::plant::test {

inline AxisParams preset(const std::string& name) {
  AxisParams p;
  axis_preset(name, p);
  return p;
}

// Advances the model in 2 ms periods (the controller tick) for duration_s with the command
// that volts_at(t) returns at the start of each period; observe(model) after each period.
inline void run_open_loop(AxisModel& model, double duration_s,
                          const std::function<double(double)>& volts_at,
                          const std::function<void(const AxisModel&)>& observe = {}) {
  constexpr double kTick = 0.002;
  const double t_end = model.state().time_s + duration_s;
  while (model.state().time_s < t_end - 1e-12) {
    model.advance(kTick, ActuatorCommand{volts_at(model.state().time_s), 0});
    if (observe) observe(model);
  }
}

// The standard open-loop scenario of the convergence test and the benchmark: dsnu25 at rest
// at 0.1 m, valve pulses both ways for 2 s.
inline double standard_pulse_volts(double t_s) {
  if (t_s >= 0.10 && t_s < 0.15) return 7.0;
  if (t_s >= 0.60 && t_s < 0.65) return 3.0;
  if (t_s >= 1.20 && t_s < 1.23) return 6.0;
  if (t_s >= 1.50 && t_s < 1.55) return 2.5;
  return 5.0;
}

}  // namespace servopneu::plant::test
