// The offline genetic tuner (sim/genetic_tuner.*) on known functions: convergence,
// bit-exact reproducibility, bounds, elitism.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "sim/genetic_tuner.hpp"

namespace s = servopneu::sim;

namespace {

double sphere(const std::vector<double>& x) {
  double sum = 0.0;
  for (double v : x) sum += (v - 1.0) * (v - 1.0);  // minimum 0 at (1, ..., 1)
  return sum;
}

double rosenbrock(const std::vector<double>& x) {
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < x.size(); ++i)
    sum += 100.0 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1.0 - x[i], 2);
  return sum;
}

std::vector<s::ParameterBound> box(std::size_t n, double lo, double hi) {
  return std::vector<s::ParameterBound>(n, s::ParameterBound{lo, hi});
}

TEST(ControlGeneticTuner, ConvergesOnSphere) {
  s::GeneticOptions o;
  o.population = 40;
  o.generations = 150;
  const auto r = s::genetic_minimize(box(5, -5.0, 5.0), sphere, o);
  EXPECT_LT(r.best_cost, 1e-3);
  for (double v : r.best) EXPECT_NEAR(v, 1.0, 0.05);
  EXPECT_EQ(r.best_cost_history.size(), o.generations + 1);
  EXPECT_EQ(r.best_cost, r.best_cost_history.back());
  EXPECT_GT(r.best_cost_history.front(), 100.0 * r.best_cost);
}

TEST(ControlGeneticTuner, ConvergesOnRosenbrock) {
  s::GeneticOptions o;
  o.population = 60;
  o.generations = 300;
  o.seed = 7;
  const auto r = s::genetic_minimize(box(2, -2.0, 2.0), rosenbrock, o);
  EXPECT_LT(r.best_cost, 1e-2);
  EXPECT_NEAR(r.best[0], 1.0, 0.1);
  EXPECT_NEAR(r.best[1], 1.0, 0.2);
}

TEST(ControlGeneticTuner, BlendCrossoverConvergesToo) {
  s::GeneticOptions o;
  o.crossover = s::GeneticCrossover::blend;
  o.generations = 150;
  const auto r = s::genetic_minimize(box(4, -5.0, 5.0), sphere, o);
  EXPECT_LT(r.best_cost, 1e-3);
}

TEST(ControlGeneticTuner, SameSeedIsBitExactDifferentSeedIsNot) {
  s::GeneticOptions o;
  o.generations = 40;
  o.seed = 42;
  const auto a = s::genetic_minimize(box(3, -2.0, 2.0), rosenbrock, o);
  const auto b = s::genetic_minimize(box(3, -2.0, 2.0), rosenbrock, o);
  EXPECT_EQ(a.best, b.best);  // exact equality of doubles, on purpose
  EXPECT_EQ(a.best_cost_history, b.best_cost_history);
  EXPECT_EQ(a.mean_cost_history, b.mean_cost_history);
  EXPECT_EQ(a.evaluations, b.evaluations);
  o.seed = 43;
  const auto c = s::genetic_minimize(box(3, -2.0, 2.0), rosenbrock, o);
  EXPECT_NE(a.best, c.best);
}

TEST(ControlGeneticTuner, ParallelEvaluationIsBitExactWithSerial) {
  s::GeneticOptions o;
  o.generations = 30;
  o.seed = 5;
  const auto serial = s::genetic_minimize(box(4, -3.0, 3.0), rosenbrock, o);
  o.threads = 2;
  const auto parallel = s::genetic_minimize(box(4, -3.0, 3.0), rosenbrock, o);
  EXPECT_EQ(serial.best, parallel.best);
  EXPECT_EQ(serial.best_cost_history, parallel.best_cost_history);
}

// A generation evaluated in one call (a cluster's way) is the same algorithm: the costs
// computed in any order land in their candidates' slots.
TEST(ControlGeneticTuner, BatchEvaluationIsBitExactWithPerCandidate) {
  s::GeneticOptions o;
  o.generations = 20;
  o.seed = 9;
  const auto single = s::genetic_minimize(box(3, -3.0, 3.0), rosenbrock, o);
  std::size_t calls = 0;
  const auto batch = s::genetic_minimize_batch(
      box(3, -3.0, 3.0),
      [&calls](const std::vector<std::vector<double>>& candidates) {
        ++calls;
        std::vector<double> costs(candidates.size());
        for (std::size_t k = candidates.size(); k-- > 0;) costs[k] = rosenbrock(candidates[k]);
        return costs;
      },
      o);
  EXPECT_EQ(single.best, batch.best);
  EXPECT_EQ(single.best_cost_history, batch.best_cost_history);
  EXPECT_EQ(single.mean_cost_history, batch.mean_cost_history);
  EXPECT_EQ(single.evaluations, batch.evaluations);
  EXPECT_EQ(calls, o.generations + 1);  // one call per generation, the initial one too
  const auto short_batch = [](const std::vector<std::vector<double>>& candidates) {
    return std::vector<double>(candidates.size() - 1, 0.0);
  };
  EXPECT_THROW(s::genetic_minimize_batch(box(2, -1.0, 1.0), short_batch, o), std::length_error);
}

TEST(ControlGeneticTuner, ElitismMakesBestCostNonIncreasing) {
  s::GeneticOptions o;
  o.generations = 80;
  const auto r = s::genetic_minimize(box(3, -2.0, 2.0), rosenbrock, o);
  for (std::size_t g = 1; g < r.best_cost_history.size(); ++g)
    EXPECT_LE(r.best_cost_history[g], r.best_cost_history[g - 1]) << g;
  // Elites are not evaluated twice.
  EXPECT_EQ(r.evaluations, o.population + o.generations * (o.population - o.elite));
}

TEST(ControlGeneticTuner, EveryCandidateWithinBounds) {
  const std::vector<s::ParameterBound> bounds{{0.0, 1.0}, {-10.0, -9.0}, {5.0, 5.0}};
  std::atomic<int> outside{0};
  const auto cost = [&](const std::vector<double>& x) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i] < bounds[i].min || x[i] > bounds[i].max) ++outside;
    return -x[0] + x[1];  // pushes x0 to its max and x1 to its min: onto the bounds
  };
  s::GeneticOptions o;
  o.mutation_sigma = 2.0;  // mutations far beyond the range must be clamped
  o.crossover = s::GeneticCrossover::blend;
  const auto r = s::genetic_minimize(bounds, cost, o);
  EXPECT_EQ(outside.load(), 0);
  EXPECT_DOUBLE_EQ(r.best[0], 1.0);
  EXPECT_DOUBLE_EQ(r.best[1], -10.0);
  EXPECT_DOUBLE_EQ(r.best[2], 5.0);
}

TEST(ControlGeneticTuner, NanCostCountsAsWorst) {
  const auto cost = [](const std::vector<double>& x) {
    return x[0] < 0.0 ? std::nan("") : sphere(x);
  };
  const auto r = s::genetic_minimize(box(2, -5.0, 5.0), cost, {});
  EXPECT_TRUE(std::isfinite(r.best_cost));
  EXPECT_GE(r.best[0], 0.0);
}

TEST(ControlGeneticTuner, TargetCostStopsEarly) {
  s::GeneticOptions o;
  o.generations = 1000;
  o.target_cost = 0.1;
  const auto r = s::genetic_minimize(box(2, -5.0, 5.0), sphere, o);
  EXPECT_LE(r.best_cost, 0.1);
  EXPECT_LT(r.best_cost_history.size(), 1001u);
}

TEST(ControlGeneticTuner, InitialPointSeedsThePopulation) {
  // The known point is the optimum: with elitism it stays the best from generation 0 on.
  s::GeneticOptions o;
  o.generations = 5;
  o.population = 6;
  o.initial = {{1.0, 1.0, 1.0}};
  const auto r = s::genetic_minimize(box(3, -5.0, 5.0), sphere, o);
  EXPECT_EQ(r.best_cost_history.front(), 0.0);
  EXPECT_EQ(r.best, (std::vector<double>{1.0, 1.0, 1.0}));
  // Outside the bounds it is clamped, never evaluated where the bounds forbid.
  o.initial = {{9.0, 1.0, 1.0}};
  const auto clamped = s::genetic_minimize(box(3, -5.0, 5.0), sphere, o);
  EXPECT_LE(clamped.best_cost_history.front(), 16.0);
  o.initial = {{1.0}};
  EXPECT_NE(s::genetic_check(box(3, -5.0, 5.0), o), "");
}

TEST(ControlGeneticTuner, ReportsEveryGeneration) {
  s::GeneticOptions o;
  o.generations = 4;
  std::vector<s::GenerationReport> seen;
  const auto r = s::genetic_minimize(box(2, -5.0, 5.0), sphere, o,
                                     [&](const s::GenerationReport& g) { seen.push_back(g); });
  ASSERT_EQ(seen.size(), o.generations + 1);
  for (std::size_t g = 0; g < seen.size(); ++g) {
    EXPECT_EQ(seen[g].generation, g);
    EXPECT_EQ(seen[g].generations, o.generations);
    EXPECT_EQ(seen[g].best_cost, r.best_cost_history[g]);
  }
  EXPECT_EQ(seen.back().evaluations, r.evaluations);
}

TEST(ControlGeneticTuner, RejectsUnusableInput) {
  EXPECT_NE(s::genetic_check({}, {}), "");
  EXPECT_NE(s::genetic_check({{1.0, 0.0}}, {}), "");
  EXPECT_NE(s::genetic_check({{0.0, std::nan("")}}, {}), "");
  s::GeneticOptions o;
  o.elite = o.population;
  EXPECT_NE(s::genetic_check(box(1, 0, 1), o), "");
  EXPECT_EQ(s::genetic_check(box(1, 0, 1), {}), "");
  EXPECT_THROW(s::genetic_minimize({}, sphere, {}), std::invalid_argument);
}

}  // namespace
