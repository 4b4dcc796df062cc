// Host instructions per tick of every workload (targets/cortex-m4/workloads.hpp), counted
// by callgrind: run plainly, the program re-runs itself under
// `valgrind --tool=callgrind`, which zeroes its counters before each workload and dumps
// them after it; the parent reads the dumps and prints instructions per tick, the ratio
// to the empty tick, and the ARM figure to compare with (measure-cortex-m4.sh).
#include <valgrind/callgrind.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include <unistd.h>

#include "targets/cortex-m4/workloads.hpp"

namespace rp = servopneu::replay;

namespace {

constexpr int kPasses = 3;
volatile float g_sink;

void run_under_callgrind() {
  for (std::size_t w = 0; w < rp::kWorkloadCount; ++w) {
    char name[32];
    rp::workload_name(w, name);
    CALLGRIND_ZERO_STATS;
    for (int p = 0; p < kPasses; ++p) rp::run_workload(w, [](float x) { g_sink = x; });
    CALLGRIND_DUMP_STATS_AT(name);
  }
}

// "summary: N" (or "totals: N") of one dump: instructions executed.
double dump_instructions(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("summary:", 0) == 0) return std::atof(line.c_str() + 8);
    if (line.rfind("totals:", 0) == 0) return std::atof(line.c_str() + 7);
  }
  return -1;
}

}  // namespace

int main(int, char** argv) {
  if (RUNNING_ON_VALGRIND) {
    run_under_callgrind();
    return 0;
  }
  const std::string out = "/tmp/servopneu-callgrind." + std::to_string(getpid());
  const std::string cmd = std::string("valgrind --tool=callgrind --callgrind-out-file=") + out +
                          " " + argv[0] + " > /dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    std::printf("firmware_instructions_bench: valgrind failed or is missing (%s)\n", cmd.c_str());
    return 1;
  }
  std::printf(
      "| workload | host instructions per tick (callgrind) | x empty tick |\n|---|---|---|\n");
  double empty = 0;
  for (std::size_t w = 0; w < rp::kWorkloadCount; ++w) {
    char name[32];
    rp::workload_name(w, name);
    const std::string dump = out + "." + std::to_string(w + 1);
    const double per_tick = dump_instructions(dump) / (kPasses * rp::kTicksPerWorkload);
    std::remove(dump.c_str());
    if (w == 0) empty = per_tick;
    std::printf("| %s | %.0f | %.1f |\n", name, per_tick, empty > 0 ? per_tick / empty : 0.0);
  }
  std::remove(out.c_str());
  return 0;
}
