// The Cortex-M4 image: replays the recorded SSI sequence through the firmware tick and
// writes each tick's line through semihosting. Built with -DREPLAY_SILENT_PASSES=N it runs
// N silent passes instead (instruction counting under qemu, see build-image.sh).
#include "targets/cortex-m4/replay.hpp"
#include "targets/cortex-m4/semihosting.hpp"

#ifndef REPLAY_SILENT_PASSES
#define REPLAY_SILENT_PASSES -1
#endif

namespace servopneu::target {
std::uint32_t stack_high_water_bytes();  // startup.cpp
}

namespace {
volatile std::uint32_t g_sink;  // keeps silent passes from being optimized away

// "# stack high-water N bytes": a comment line, ignored by compare_replay.py.
void report_stack() {
  char line[48] = "# stack high-water ";
  char* p = line + 19;
  servopneu::target::put_decimal(p, servopneu::target::stack_high_water_bytes());
  for (const char* s = " bytes\n"; *s != '\0'; ++s) *p++ = *s;
  *p = '\0';
  servopneu::target::semihost_write0(line);
}
}  // namespace

int firmware_main() {
  if constexpr (REPLAY_SILENT_PASSES >= 0) {
    servopneu::replay::run([](const char* line) { g_sink = g_sink + std::uint8_t(line[90]); },
                           REPLAY_SILENT_PASSES);
  } else {
    servopneu::replay::run([](const char* line) { servopneu::target::semihost_write0(line); });
    report_stack();
  }
  return 0;
}
