// Host cost of the firmware tick and its parts (targets/cortex-m4/workloads.hpp, the same
// code the Cortex-M4 image counts instructions of): ns per tick for every workload, every
// law of the LawBank inside the full tick, and the ratio to the empty tick and to the
// tick without a law, measured in this process. Budget: 2 ms per tick.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "targets/cortex-m4/workloads.hpp"

namespace rp = servopneu::replay;

namespace {

void BM_Workload(benchmark::State& state, std::size_t w) {
  float acc = 0;
  for (auto _ : state) {
    rp::run_workload(w, [&](float x) { benchmark::DoNotOptimize(acc += x); });
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(rp::kTicksPerWorkload));
  state.counters["ns_per_tick"] =
      benchmark::Counter(static_cast<double>(state.iterations() * rp::kTicksPerWorkload),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Collects ns per tick per workload to print the ratios after the usual table.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.error_occurred) continue;
      const auto it = r.counters.find("ns_per_tick");
      if (it != r.counters.end()) ns_[r.benchmark_name()] = it->second.value * 1e9;
    }
  }

  void print_ratios() const {
    const double empty = find(0), no_law = find(rp::kTickNoLaw);
    std::printf(
        "\n| workload | host ns per tick | x empty tick | law alone, ns (tick - tick_no_law) | "
        "share of the 2 ms tick |\n|---|---|---|---|---|\n");
    for (std::size_t w = 0; w < rp::kWorkloadCount; ++w) {
      char name[32];
      rp::workload_name(w, name);
      const double ns = find(w);
      std::string law = "";
      if (w >= rp::kFirstLaw) law = std::to_string(static_cast<int>(ns - no_law + 0.5));
      std::printf("| %s | %.1f | %.1f | %s | %.5f %% |\n", name, ns, ns / empty, law.c_str(),
                  ns / 2e6 * 100);
    }
  }

 private:
  double find(std::size_t w) const {
    char name[32];
    rp::workload_name(w, name);
    const auto it = ns_.find(std::string("tick/") + name);
    return it == ns_.end() ? 0.0 : it->second;
  }
  std::map<std::string, double> ns_;
};

}  // namespace

int main(int argc, char** argv) {
  for (std::size_t w = 0; w < rp::kWorkloadCount; ++w) {
    char name[32];
    rp::workload_name(w, name);
    benchmark::RegisterBenchmark((std::string("tick/") + name).c_str(),
                                 [w](benchmark::State& st) { BM_Workload(st, w); });
  }
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
