// Sweep throughput on this machine: the thesis robustness grid
// (scenarios/robustness/default.toml, 2592 closed-loop runs of 1.5 s) on every core, in the
// same run: the point path before (each point a full run_scenario: every trace column and
// the summary, of which the sweep keeps the metrics) against the sweep's path (run_sweep:
// closed_loop_metrics, the metrics' columns only), whose metrics must be equal bit for bit;
// then the twin's fixed 250 us steps (IntegratorParams::long_steps = false, the default)
// against the long steps: simulated seconds per wall second and the ratios. Accuracy: on
// a sample of the points, the largest position difference of each path's trace to the same
// run on the reference integrator (Dormand-Prince, rtol 1e-9), and how many sweep verdicts
// (pass/fail) differ between the two paths over the whole grid. Prints figures; asserts
// nothing about time.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/closed_loop.hpp"
#include "sim/sweep.hpp"

namespace {

using namespace servopneu;

std::vector<sim::SweepPoint> with_long_steps(std::vector<sim::SweepPoint> points, bool on) {
  for (auto& p : points) p.scenario.axis.integrator.long_steps = on;
  return points;
}

double max_x_difference_um(const sim::Scenario& a, const sim::Scenario& b) {
  const sim::RunResult ra = sim::run_scenario(a);
  const sim::RunResult rb = sim::run_scenario(b);
  const std::vector<double> xa = ra.trace.column("x_m");
  const std::vector<double> xb = rb.trace.column("x_m");
  double d = 0.0;
  for (std::size_t i = 0; i < std::min(xa.size(), xb.size()); ++i) {
    d = std::max(d, std::abs(xa[i] - xb[i]));
  }
  return d * 1e6;
}

}  // namespace

int main() {
  const std::string path = std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/robustness/default.toml";
  const sim::Grid grid = sim::load_grid(path);
  auto clock_start = std::chrono::steady_clock::now();
  const std::vector<sim::SweepPoint> points = sim::expand_grid(grid);
  const double expand_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  // Before: every point read and parsed the base file again (load_scenario).
  clock_start = std::chrono::steady_clock::now();
  sim::run_in_parallel(points.size(), sim::default_jobs(), [&](std::size_t i) {
    (void)sim::load_scenario(grid.base_path, points[i].overrides);
  });
  const double reload_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - clock_start).count();
  double simulated_s = 0.0;
  for (const auto& p : points) simulated_s += p.scenario.run.duration_s;
  const unsigned jobs = sim::default_jobs();
  std::printf("robustness grid: %zu runs, %.0f simulated s, %u threads\n", points.size(),
              simulated_s, jobs);
  std::printf(
      "  the grid's points: %.3f s (base parsed once) vs %.3f s loading the base file per point"
      " (before): %.2fx\n",
      expand_s, reload_s, reload_s / expand_s);
  // Before: what run_sweep_point did until the metrics-only path.
  std::vector<sim::SweepRun> before(points.size());
  const auto start = std::chrono::steady_clock::now();
  sim::run_in_parallel(points.size(), jobs, [&](std::size_t i) {
    try {
      before[i].metrics =
          sim::run_scenario(points[i].scenario).summary.value("metrics", nlohmann::json());
      before[i].failure = sim::failure_reason(before[i].metrics);
    } catch (const std::exception& e) {
      before[i].run_error = true;
      before[i].failure = std::string("run failed: ") + e.what();
    }
  });
  const double before_wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const sim::SweepResult fixed = sim::run_sweep(grid, with_long_steps(points, false), jobs, {});
  std::size_t differ = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (before[i].metrics.dump() != fixed.runs[i].metrics.dump() ||
        before[i].failure != fixed.runs[i].failure)
      ++differ;
  }
  std::printf("  full runs (before)   %7.2f s wall  %7.0f simulated s per wall s\n", before_wall_s,
              simulated_s / before_wall_s);
  std::printf("  metrics path (sweep) %7.2f s wall  %7.0f simulated s per wall s\n", fixed.wall_s,
              simulated_s / fixed.wall_s);
  std::printf("  metrics path / full runs: %.2fx faster; points whose metrics differ: %zu of %zu\n",
              before_wall_s / fixed.wall_s, differ, points.size());
  const sim::SweepResult fast = sim::run_sweep(grid, with_long_steps(points, true), jobs, {});
  std::printf("  fixed steps  %7.2f s wall  %7.0f simulated s per wall s\n", fixed.wall_s,
              simulated_s / fixed.wall_s);
  std::printf("  long steps   %7.2f s wall  %7.0f simulated s per wall s\n", fast.wall_s,
              simulated_s / fast.wall_s);
  std::printf("  long / fixed: %.2fx faster\n", fixed.wall_s / fast.wall_s);
  std::size_t verdicts = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (fixed.runs[i].failure.empty() != fast.runs[i].failure.empty()) ++verdicts;
  }
  std::printf("  pass/fail verdicts that differ between the paths: %zu of %zu\n", verdicts,
              points.size());

  // Every 108th point: each start, step and axis appears.
  double worst_fixed = 0.0, worst_long = 0.0;
  std::size_t sampled = 0;
  for (std::size_t i = 0; i < points.size(); i += 108) {
    sim::Scenario reference = points[i].scenario;
    reference.axis.integrator.mode = plant::IntegratorMode::reference;
    sim::Scenario f = points[i].scenario;
    f.axis.integrator.long_steps = false;
    sim::Scenario l = points[i].scenario;
    l.axis.integrator.long_steps = true;
    worst_fixed = std::max(worst_fixed, max_x_difference_um(f, reference));
    worst_long = std::max(worst_long, max_x_difference_um(l, reference));
    ++sampled;
  }
  std::printf(
      "  %zu sampled runs, max |x - x_ref| (closed loop, reference rtol 1e-9): fixed %.3f"
      " um, long %.3f um\n",
      sampled, worst_fixed, worst_long);
  return 0;
}
