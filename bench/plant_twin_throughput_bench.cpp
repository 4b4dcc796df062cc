// Throughput of the physics twin's fast mode, today's path (fixed 250 us steps) against the
// long steps (IntegratorParams::long_steps: ticks taken in steps near the stability limit,
// each checked by the embedded error estimate), measured in the same run on the benchmark
// scenarios of plant_integrator_bench plus a 10 s open-loop pulse: simulated seconds per
// CPU second of one thread, the ratio new/old, and each path's largest position error
// against the tight reference (Dormand-Prince, rtol 1e-11). Prints figures; asserts nothing
// about time.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "plant/axis_model.hpp"

namespace {

using servopneu::plant::ActuatorCommand;
using servopneu::plant::AxisModel;
using servopneu::plant::AxisParams;
using servopneu::plant::IntegratorMode;

constexpr double kTickS = 0.002;

struct Scenario {
  const char* name;
  double payload_kg;
  double start_m;
  double duration_s;
  double (*volts)(double t_s);
};

double pulse_volts(double t_s) {
  // tests/plant/plant_test_support.hpp's standard_pulse_volts.
  if (t_s >= 0.10 && t_s < 0.15) return 7.0;
  if (t_s >= 0.60 && t_s < 0.65) return 3.0;
  if (t_s >= 1.20 && t_s < 1.23) return 6.0;
  if (t_s >= 1.50 && t_s < 1.55) return 2.5;
  return 5.0;
}

double sine_volts(double t_s) {
  return 5.0 + 0.6 * std::sin(2.0 * 3.141592653589793 * 2.0 * t_s);
}

double short_pulse_volts(double t_s) {
  // scenarios/open_loop/valve_pulse.toml: 5.6 V for 10 ms, then the closed centre.
  return t_s >= 0.1 && t_s < 0.11 ? 5.6 : 5.0;
}

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct Run {
  std::vector<double> x_m;
  double cpu_s = 0.0;
  long steps = 0;
  long long_taken = 0;
  long long_refused = 0;
};

AxisParams axis(const Scenario& sc, IntegratorMode mode, bool long_steps, double tolerance,
                double long_tolerance = 0.0) {
  AxisParams p;
  servopneu::plant::axis_preset("dsnu25", p);
  p.load.payload_kg = sc.payload_kg;
  p.integrator.mode = mode;
  p.integrator.long_steps = long_steps;
  if (mode == IntegratorMode::reference) p.integrator.reference_tolerance = tolerance;
  if (long_tolerance > 0.0) p.integrator.long_step_tolerance = long_tolerance;
  return p;
}

Run simulate(const Scenario& sc, const AxisParams& params) {
  AxisModel model(params);
  model.reset_at_rest(sc.start_m);
  const auto ticks = static_cast<int>(std::lround(sc.duration_s / kTickS));
  Run run;
  run.x_m.reserve(static_cast<std::size_t>(ticks));
  const double start = thread_cpu_s();
  for (int k = 0; k < ticks; ++k) {
    model.advance(kTickS, ActuatorCommand{sc.volts(model.state().time_s), 0});
    run.x_m.push_back(model.state().x_m);
  }
  run.cpu_s = thread_cpu_s() - start;
  run.steps = model.integration_steps();
  run.long_taken = model.long_steps_taken();
  run.long_refused = model.long_steps_refused();
  return run;
}

// Best of several repeats: the machine is shared, the minimum is the least disturbed.
Run best_of(const Scenario& sc, const AxisParams& params, int repeats) {
  Run best = simulate(sc, params);
  for (int i = 1; i < repeats; ++i) {
    Run r = simulate(sc, params);
    if (r.cpu_s < best.cpu_s) best = std::move(r);
  }
  return best;
}

double max_error_um(const Run& a, const Run& truth) {
  double e = 0.0;
  for (std::size_t i = 0; i < a.x_m.size(); ++i) {
    e = std::max(e, std::abs(a.x_m[i] - truth.x_m[i]));
  }
  return e * 1e6;
}

}  // namespace

int main() {
  constexpr int kRepeats = 9;
  const Scenario scenarios[] = {
      {"pulses, 2 s (bare dsnu25)", 0.0, 0.1, 2.0, pulse_volts},
      {"2 Hz valve sine, 2 s (bare dsnu25)", 0.0, 0.1, 2.0, sine_volts},
      {"valve_pulse.toml, 10 s (1 kg)", 1.0, 0.1, 10.0, short_pulse_volts},
  };
  std::printf(
      "fast mode: fixed 250 us steps (today) vs long steps, one thread, best of %d, x real"
      " time = simulated s per CPU s\n",
      kRepeats);
  for (const Scenario& sc : scenarios) {
    const Run truth = simulate(sc, axis(sc, IntegratorMode::reference, false, 1e-11));
    const Run fixed = best_of(sc, axis(sc, IntegratorMode::fast, false, 0.0), kRepeats);
    const Run fast = best_of(sc, axis(sc, IntegratorMode::fast, true, 0.0), kRepeats);
    std::printf("%s\n", sc.name);
    std::printf("  fixed steps  %8.0f x real time  %7ld steps  max |x - x_ref| %6.3f um\n",
                sc.duration_s / fixed.cpu_s, fixed.steps, max_error_um(fixed, truth));
    std::printf(
        "  long steps   %8.0f x real time  %7ld steps  max |x - x_ref| %6.3f um"
        "  (%ld segments long, %ld refused)\n",
        sc.duration_s / fast.cpu_s, fast.steps, max_error_um(fast, truth), fast.long_taken,
        fast.long_refused);
    std::printf("  long / fixed: %.2fx faster\n", fixed.cpu_s / fast.cpu_s);
    for (const double tol : {1e-8, 1e-7, 1e-6, 1e-5}) {
      const Run r = best_of(sc, axis(sc, IntegratorMode::fast, true, 0.0, tol), 3);
      std::printf(
          "  long steps at tolerance %g: %8.0f x real time  max |x - x_ref| %6.3f um"
          "  (%ld long, %ld refused)\n",
          tol, sc.duration_s / r.cpu_s, max_error_um(r, truth), r.long_taken, r.long_refused);
    }
  }
  return 0;
}
