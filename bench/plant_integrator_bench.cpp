// Speed and accuracy of the physics twin's integrators on the standard open-loop scenario
// (dsnu25 at rest at 0.1 m, valve pulses both ways for 2 s, LuGre friction): simulated
// seconds per wall-clock second of the fast mode (at several steps) and of the reference mode
// in the same run, and the fast mode's largest position error against a tight reference.
// Prints figures; asserts nothing about time.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "plant/axis_model.hpp"

namespace {

using servopneu::plant::ActuatorCommand;
using servopneu::plant::AxisModel;
using servopneu::plant::AxisParams;
using servopneu::plant::IntegratorMode;

constexpr double kTickS = 0.002;
constexpr int kTicks = 1000;  // 2 s

double sine_volts(double t_s) {
  // Continuous motion: a 2 Hz valve sine, no rest phases (the adaptive reference cannot coast).
  return 5.0 + 0.6 * std::sin(2.0 * 3.141592653589793 * 2.0 * t_s);
}

double pulse_volts(double t_s) {
  // The same scenario as tests/plant/plant_test_support.hpp's standard_pulse_volts.
  if (t_s >= 0.10 && t_s < 0.15) return 7.0;
  if (t_s >= 0.60 && t_s < 0.65) return 3.0;
  if (t_s >= 1.20 && t_s < 1.23) return 6.0;
  if (t_s >= 1.50 && t_s < 1.55) return 2.5;
  return 5.0;
}

struct Run {
  std::vector<double> x_m;
  double wall_s = 0.0;
  double cpu_s = 0.0;  // this thread's CPU time: what one core delivers on a shared machine
  long steps = 0;
};

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using Command = double (*)(double);

Run simulate(const AxisParams& params, Command volts = pulse_volts) {
  AxisModel model(params);
  model.reset_at_rest(0.1);
  Run run;
  run.x_m.reserve(kTicks);
  const auto start = std::chrono::steady_clock::now();
  const double cpu_start = thread_cpu_s();
  for (int k = 0; k < kTicks; ++k) {
    model.advance(kTickS, ActuatorCommand{volts(model.state().time_s), 0});
    run.x_m.push_back(model.state().x_m);
  }
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.cpu_s = thread_cpu_s() - cpu_start;
  run.steps = model.integration_steps();
  return run;
}

// Best of several repeats: the machine is shared, the minimum is the least disturbed.
Run best_of(const AxisParams& params, int repeats, Command volts = pulse_volts) {
  Run best = simulate(params, volts);
  for (int i = 1; i < repeats; ++i) {
    Run r = simulate(params, volts);
    if (r.wall_s < best.wall_s) {
      const double cpu_best = std::min(best.cpu_s, r.cpu_s);
      best = std::move(r);
      best.cpu_s = cpu_best;
    } else {
      best.cpu_s = std::min(best.cpu_s, r.cpu_s);
    }
  }
  return best;
}

double max_error_m(const Run& a, const Run& b) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.x_m.size(); ++i) e = std::max(e, std::abs(a.x_m[i] - b.x_m[i]));
  return e;
}

AxisParams axis(IntegratorMode mode, double fast_step_s, double tolerance) {
  AxisParams p;
  servopneu::plant::axis_preset("dsnu25", p);
  p.integrator.mode = mode;
  if (fast_step_s > 0.0) p.integrator.fast_step_s = fast_step_s;
  if (tolerance > 0.0) p.integrator.reference_tolerance = tolerance;
  return p;
}

void print(const std::string& name, const Run& run, const Run& truth) {
  const double simulated_s = kTicks * kTickS;
  std::printf(
      "%-40s %7.0f x real time (wall) %7.0f x (cpu)  %6ld steps  %7.3f ms wall  "
      "max |x - x_ref| %7.3f um\n",
      name.c_str(), simulated_s / run.wall_s, simulated_s / run.cpu_s, run.steps, run.wall_s * 1e3,
      max_error_m(run, truth) * 1e6);
}

}  // namespace

int main() {
  constexpr int kRepeats = 15;
  std::printf("standard open-loop scenario: dsnu25, valve pulses, 2 s simulated, %d repeats\n",
              kRepeats);
  const Run truth = simulate(axis(IntegratorMode::reference, 0.0, 1e-11));
  const Run reference = best_of(axis(IntegratorMode::reference, 0.0, 0.0), kRepeats);
  print("reference (Dormand-Prince, rtol 1e-9)", reference, truth);
  print("reference (rtol 1e-11, the truth)", truth, truth);
  const Run fast_default = best_of(axis(IntegratorMode::fast, 0.0, 0.0), kRepeats);
  print("fast (ETDRK4, default step)", fast_default, truth);
  for (const double h : {400e-6, 100e-6, 50e-6, 25e-6}) {
    const Run r = best_of(axis(IntegratorMode::fast, h, 0.0), kRepeats);
    print("fast (ETDRK4, " + std::to_string(static_cast<int>(h * 1e6)) + " us requested)", r,
          truth);
  }
  std::printf("fast default vs reference rtol 1e-9: %.2fx faster (wall), %.2fx (cpu)\n",
              reference.wall_s / fast_default.wall_s, reference.cpu_s / fast_default.cpu_s);

  std::printf("\ncontinuous-motion scenario: dsnu25, 2 Hz valve sine 5 +- 0.6 V, 2 s simulated\n");
  const Run sine_truth = simulate(axis(IntegratorMode::reference, 0.0, 1e-11), sine_volts);
  const Run sine_reference =
      best_of(axis(IntegratorMode::reference, 0.0, 0.0), kRepeats, sine_volts);
  const Run sine_fast = best_of(axis(IntegratorMode::fast, 0.0, 0.0), kRepeats, sine_volts);
  print("reference (Dormand-Prince, rtol 1e-9)", sine_reference, sine_truth);
  print("fast (ETDRK4, default step)", sine_fast, sine_truth);
  std::printf("fast default vs reference rtol 1e-9: %.2fx faster (wall), %.2fx (cpu)\n",
              sine_reference.wall_s / sine_fast.wall_s, sine_reference.cpu_s / sine_fast.cpu_s);
  return 0;
}
