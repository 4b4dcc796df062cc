// Instruction counting image: runs every workload of workloads.hpp once, calling
// replay_marker(w) before workload w and replay_marker(kWorkloadCount) at the end.
// measure-cortex-m4.sh runs it under qemu with one instruction per translation block
// and counts the instructions executed between consecutive markers.
#include "targets/cortex-m4/workloads.hpp"

namespace {
volatile float g_sink;
}

extern "C" __attribute__((noinline, used)) void replay_marker(std::uint32_t id) {
  asm volatile("" ::"r"(id) : "memory");
}

int firmware_main() {
  for (std::size_t w = 0; w < servopneu::replay::kWorkloadCount; ++w) {
    replay_marker(static_cast<std::uint32_t>(w));
    servopneu::replay::run_workload(w, [](float x) { g_sink = x; });
  }
  replay_marker(static_cast<std::uint32_t>(servopneu::replay::kWorkloadCount));
  return 0;
}
