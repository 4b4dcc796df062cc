#include "sim/genetic_tuner.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <thread>

namespace servopneu::sim {

namespace {

// std::mt19937_64 is specified bit for bit by the standard; the standard distributions
// are not, so the variates are drawn here from the raw bits.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }  // [0, 1)
  std::size_t index(std::size_t n) { return static_cast<std::size_t>(uniform() * n); }
  double normal() {                     // Box-Muller, one variate per call
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * 3.14159265358979323846 * u2);
  }

 private:
  std::mt19937_64 engine_;
};

struct Individual {
  std::vector<double> genes;
  double cost = std::numeric_limits<double>::infinity();
  bool evaluated = false;
};

double sanitize(double c) {
  return std::isnan(c) ? std::numeric_limits<double>::infinity() : c;
}

// Every individual not yet evaluated gets its cost from one batch call.
void evaluate(std::vector<Individual>& pop, const BatchCostFunction& cost,
              std::size_t& evaluations) {
  std::vector<std::size_t> todo;
  std::vector<std::vector<double>> candidates;
  for (std::size_t i = 0; i < pop.size(); ++i)
    if (!pop[i].evaluated) {
      todo.push_back(i);
      candidates.push_back(pop[i].genes);
    }
  if (todo.empty()) return;
  const std::vector<double> costs = cost(candidates);
  if (costs.size() != todo.size())
    throw std::length_error("genetic_minimize: the batch cost returned " +
                            std::to_string(costs.size()) + " costs for " +
                            std::to_string(todo.size()) + " candidates");
  evaluations += todo.size();
  for (std::size_t k = 0; k < todo.size(); ++k) {
    pop[todo[k]].cost = sanitize(costs[k]);
    pop[todo[k]].evaluated = true;
  }
}

// A per-candidate cost on `threads` threads as one batch; each cost lands in its
// candidate's slot, never in completion order.
BatchCostFunction on_threads(const CostFunction& cost, unsigned threads) {
  return [&cost, threads](const std::vector<std::vector<double>>& candidates) {
    std::vector<double> costs(candidates.size());
    if (threads <= 1 || candidates.size() <= 1) {
      for (std::size_t k = 0; k < candidates.size(); ++k) costs[k] = cost(candidates[k]);
      return costs;
    }
    std::atomic<std::size_t> next{0};
    const auto worker = [&] {
      for (std::size_t k = next++; k < candidates.size(); k = next++)
        costs[k] = cost(candidates[k]);
    };
    std::vector<std::thread> pool;
    const unsigned n = std::min<unsigned>(threads, static_cast<unsigned>(candidates.size()));
    for (unsigned t = 0; t < n; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    return costs;
  };
}

// Indices sorted by cost, ties by index: a total order, so elitism is reproducible.
std::vector<std::size_t> ranking(const std::vector<Individual>& pop) {
  std::vector<std::size_t> idx(pop.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::stable_sort(idx.begin(), idx.end(),
                   [&](std::size_t a, std::size_t b) { return pop[a].cost < pop[b].cost; });
  return idx;
}

const Individual& tournament(const std::vector<Individual>& pop, std::size_t size, Rng& rng) {
  std::size_t best = rng.index(pop.size());
  for (std::size_t k = 1; k < size; ++k) {
    const std::size_t c = rng.index(pop.size());
    if (pop[c].cost < pop[best].cost || (pop[c].cost == pop[best].cost && c < best)) best = c;
  }
  return pop[best];
}

void crossover(std::vector<double>& a, std::vector<double>& b, const GeneticOptions& o, Rng& rng) {
  for (std::size_t g = 0; g < a.size(); ++g) {
    const double x1 = a[g];
    const double x2 = b[g];
    if (o.crossover == GeneticCrossover::sbx) {
      // Simulated binary crossover (Deb & Agrawal 1995).
      const double u = rng.uniform();
      const double e = 1.0 / (o.sbx_eta + 1.0);
      const double beta = u <= 0.5 ? std::pow(2.0 * u, e) : std::pow(1.0 / (2.0 * (1.0 - u)), e);
      a[g] = 0.5 * ((1.0 + beta) * x1 + (1.0 - beta) * x2);
      b[g] = 0.5 * ((1.0 - beta) * x1 + (1.0 + beta) * x2);
    } else {
      // BLX-alpha (Eshelman & Schaffer 1993): uniform on the parents' span widened by alpha.
      const double lo = std::min(x1, x2);
      const double hi = std::max(x1, x2);
      const double d = o.blend_alpha * (hi - lo);
      a[g] = lo - d + rng.uniform() * (hi - lo + 2.0 * d);
      b[g] = lo - d + rng.uniform() * (hi - lo + 2.0 * d);
    }
  }
}

void mutate(std::vector<double>& x, const std::vector<ParameterBound>& bounds, double pm,
            const GeneticOptions& o, Rng& rng) {
  for (std::size_t g = 0; g < x.size(); ++g) {
    if (rng.uniform() < pm)
      x[g] += o.mutation_sigma * (bounds[g].max - bounds[g].min) * rng.normal();
    x[g] = std::clamp(x[g], bounds[g].min, bounds[g].max);
  }
}

void record(const std::vector<Individual>& pop, std::size_t best, GeneticResult& r) {
  r.best_cost_history.push_back(pop[best].cost);
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& ind : pop)
    if (std::isfinite(ind.cost)) {
      sum += ind.cost;
      ++n;
    }
  r.mean_cost_history.push_back(n ? sum / static_cast<double>(n)
                                  : std::numeric_limits<double>::infinity());
}

}  // namespace

std::string genetic_check(const std::vector<ParameterBound>& bounds, const GeneticOptions& o) {
  if (bounds.empty()) return "no parameters to tune";
  for (std::size_t i = 0; i < bounds.size(); ++i)
    if (!(std::isfinite(bounds[i].min) && std::isfinite(bounds[i].max) &&
          bounds[i].min <= bounds[i].max))
      return "parameter " + std::to_string(i) + ": bounds must be finite with min <= max";
  if (o.population < 2) return "population must be at least 2";
  if (o.tournament_size < 1) return "tournament_size must be at least 1";
  if (o.elite >= o.population) return "elite must be smaller than the population";
  if (!(o.crossover_probability >= 0.0 && o.crossover_probability <= 1.0))
    return "crossover_probability must be in [0, 1]";
  if (!(o.mutation_probability <= 1.0)) return "mutation_probability must be <= 1";
  if (!(o.mutation_sigma >= 0.0)) return "mutation_sigma must be >= 0";
  if (!(o.sbx_eta >= 0.0)) return "sbx_eta must be >= 0";
  if (!(o.blend_alpha >= 0.0)) return "blend_alpha must be >= 0";
  for (const auto& point : o.initial)
    if (point.size() != bounds.size())
      return "an initial point has " + std::to_string(point.size()) + " values for " +
             std::to_string(bounds.size()) + " parameters";
  for (const auto& point : o.initial)
    for (double x : point)
      if (!std::isfinite(x)) return "an initial point must be finite";
  return {};
}

GeneticResult genetic_minimize(const std::vector<ParameterBound>& bounds, const CostFunction& cost,
                               const GeneticOptions& o, const GenerationCallback& on_generation) {
  const unsigned threads =
      o.threads == 0 ? std::max(1u, std::thread::hardware_concurrency()) : o.threads;
  return genetic_minimize_batch(bounds, on_threads(cost, threads), o, on_generation);
}

GeneticResult genetic_minimize_batch(const std::vector<ParameterBound>& bounds,
                                     const BatchCostFunction& cost, const GeneticOptions& o,
                                     const GenerationCallback& on_generation) {
  if (const std::string why = genetic_check(bounds, o); !why.empty())
    throw std::invalid_argument("genetic_minimize: " + why);
  const double pm = o.mutation_probability < 0.0 ? 1.0 / static_cast<double>(bounds.size())
                                                 : o.mutation_probability;
  Rng rng(o.seed);
  GeneticResult r;

  std::vector<Individual> pop(o.population);
  for (auto& ind : pop) {
    ind.genes.resize(bounds.size());
    for (std::size_t g = 0; g < bounds.size(); ++g)
      ind.genes[g] = bounds[g].min + rng.uniform() * (bounds[g].max - bounds[g].min);
  }
  for (std::size_t k = 0; k < o.initial.size() && k < pop.size(); ++k)
    for (std::size_t g = 0; g < bounds.size(); ++g)
      pop[k].genes[g] = std::clamp(o.initial[k][g], bounds[g].min, bounds[g].max);
  const auto report = [&](std::size_t gen, double best_cost) {
    if (on_generation) on_generation({gen, o.generations, best_cost, r.evaluations});
  };
  evaluate(pop, cost, r.evaluations);
  std::vector<std::size_t> order = ranking(pop);
  record(pop, order[0], r);
  report(0, pop[order[0]].cost);

  for (std::size_t gen = 0; gen < o.generations && pop[order[0]].cost > o.target_cost; ++gen) {
    std::vector<Individual> next;
    next.reserve(o.population);
    for (std::size_t e = 0; e < o.elite; ++e) next.push_back(pop[order[e]]);  // keeps its cost
    while (next.size() < o.population) {
      Individual a{tournament(pop, o.tournament_size, rng).genes};
      Individual b{tournament(pop, o.tournament_size, rng).genes};
      if (rng.uniform() < o.crossover_probability) crossover(a.genes, b.genes, o, rng);
      mutate(a.genes, bounds, pm, o, rng);
      mutate(b.genes, bounds, pm, o, rng);
      next.push_back(std::move(a));
      if (next.size() < o.population) next.push_back(std::move(b));
    }
    pop = std::move(next);
    evaluate(pop, cost, r.evaluations);
    order = ranking(pop);
    record(pop, order[0], r);
    report(gen + 1, pop[order[0]].cost);
  }
  r.best = pop[order[0]].genes;
  r.best_cost = pop[order[0]].cost;
  return r;
}

}  // namespace servopneu::sim
