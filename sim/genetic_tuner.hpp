#pragma once
// Offline tuner: a seeded, reproducible real-coded genetic algorithm (host side).
// Tournament selection, SBX or blend (BLX-alpha) crossover, gaussian mutation scaled to
// each parameter's range, elitism, box bounds. Minimizes cost(params); a NaN cost counts
// as +infinity. The same seed and options give bit-identical results for any number of
// threads (costs are stored by individual, never in completion order), provided the
// cost function itself is deterministic.
// (Debian packages no GA library for C++; this is small enough to own.)
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace servopneu::sim {

struct ParameterBound {
  double min = 0.0;
  double max = 1.0;
};

enum class GeneticCrossover { sbx, blend };

struct GeneticOptions {
  std::size_t population = 40;
  std::size_t generations = 100;
  std::size_t tournament_size = 3;
  GeneticCrossover crossover = GeneticCrossover::sbx;
  double crossover_probability = 0.9;  // per pair of parents
  double sbx_eta = 15.0;               // SBX distribution index: larger = children nearer parents
  double blend_alpha = 0.5;            // BLX-alpha: how far beyond the parents children may go
  double mutation_probability = -1.0;  // per gene; < 0 means 1 / number of parameters
  double mutation_sigma = 0.1;         // standard deviation, as a fraction of the range
  std::size_t elite = 2;               // best individuals copied unchanged
  std::uint64_t seed = 1;
  unsigned threads = 1;         // cost evaluations in parallel; 0 = hardware threads
  double target_cost = -1e300;  // stop early once the best cost is <= this
  // Known points (e.g. the current parameters) that replace the first random individuals
  // of the initial population, clamped into the bounds. With elitism the result is then
  // never worse than the best of them. The random draws are the same with or without them.
  std::vector<std::vector<double>> initial;
};

// Called after each generation is evaluated: generation 0 is the initial population, the
// last is `generations` (or earlier when target_cost stops the run).
struct GenerationReport {
  std::size_t generation = 0;
  std::size_t generations = 0;
  double best_cost = 0.0;
  std::size_t evaluations = 0;  // so far
};
using GenerationCallback = std::function<void(const GenerationReport&)>;

struct GeneticResult {
  std::vector<double> best;  // best parameters found
  double best_cost = 0.0;
  std::vector<double> best_cost_history;  // best cost after each generation (0 = initial)
  std::vector<double> mean_cost_history;  // mean finite cost of each generation
  std::size_t evaluations = 0;            // calls of the cost function
};

using CostFunction = std::function<double(const std::vector<double>&)>;
// The costs of one generation's new candidates at once, in their order: a cluster
// evaluates them side by side (servopneu.tune on Dask). Must return one cost per candidate.
using BatchCostFunction =
    std::function<std::vector<double>(const std::vector<std::vector<double>>&)>;

// Empty string when usable, else what is wrong (bounds or options).
std::string genetic_check(const std::vector<ParameterBound>& bounds, const GeneticOptions& options);

// Throws std::invalid_argument with genetic_check()'s text when the input is unusable.
GeneticResult genetic_minimize(const std::vector<ParameterBound>& bounds, const CostFunction& cost,
                               const GeneticOptions& options = {},
                               const GenerationCallback& on_generation = {});
// The same algorithm with each generation evaluated by one call (options.threads unused):
// the same seed and options give the same result as genetic_minimize with the same costs.
// Throws std::length_error when the batch returns a wrong number of costs.
GeneticResult genetic_minimize_batch(const std::vector<ParameterBound>& bounds,
                                     const BatchCostFunction& cost,
                                     const GeneticOptions& options = {},
                                     const GenerationCallback& on_generation = {});

}  // namespace servopneu::sim
