// The real-time twin locks the memory its tick works in, not the whole process: threads
// of the host links (eight Modbus clients, the web server) started afterwards, with their
// stacks and malloc arenas, stay unlocked.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

#include "sim/realtime_twin.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {
namespace {

TEST(RealtimeTwinMemory, LocksWhatTheTickNeedsNotTheHostLinksThreads) {
  RealtimeTwin twin(default_closed_loop_scenario({}));
  if (!twin.lock_memory()) GTEST_SKIP() << "the host does not allow mlockall";
  // Eight client threads, as the Modbus server starts for eight connections: each
  // allocates (a malloc arena of its own) and waits on its stack.
  std::atomic<bool> stop{false};
  std::vector<std::thread> clients;
  for (int i = 0; i < 8; ++i) {
    clients.emplace_back([&stop] {
      void* block = std::malloc(256 * 1024);
      std::memset(block, 1, 256 * 1024);
      while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::free(block);
    });
  }
  std::atomic<bool> never{false};
  twin.run(never, 0.2);
  stop = true;
  for (auto& t : clients) t.join();
  const RealtimeStats s = twin.stats();
  EXPECT_GT(s.ticks, 50u);
  EXPECT_GT(s.locked_memory_kb, 0u);
  // Locking every thread's 8 MB stack and 64 MB arena too came to 1.09 GB with eight
  // clients; what the tick uses (code, heap, one stack) is a few tens of MB.
  EXPECT_LT(s.locked_memory_kb, 128u * 1024) << s.locked_memory_kb << " kB locked";
}

}  // namespace
}  // namespace servopneu::sim
