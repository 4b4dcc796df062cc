// Host twin of the Cortex-M4 image: the same replay, lines to stdout.
#include <cstdio>

#include "targets/cortex-m4/replay.hpp"

int main() {
  servopneu::replay::run([](const char* line) { std::fputs(line, stdout); });
  return 0;
}
