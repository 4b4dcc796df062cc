#!/usr/bin/env bash
# ARM instructions per tick of every workload (workloads.hpp) on the Cortex-M4 image:
# qemu runs measure_cortex_m4.cpp one instruction per translation block (-singlestep)
# and logs each executed instruction; the count between replay_marker() calls is the
# workload's, divided by its 1000 ticks. Instructions, not cycles: qemu is not cycle
# accurate (a Cortex-M4 needs about 1-1.5 cycles per instruction on such code, more
# for divisions, VSQRT and flash wait states).
# Prints a markdown table; the budget column is the share of a 2 ms tick at 168 MHz
# (336000 cycles) taking one cycle per instruction.
# Usage: measure-cortex-m4.sh OUT_DIR. Exits 1, naming the tool and its package, without
# the ARM compiler or qemu.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: measure-cortex-m4.sh OUT_DIR}
source "$root/targets/cortex-m4/flags.sh"
require_tools measure-cortex-m4 "$ARM_CXX" "$ARM_NM" "$ARM_SIZE" qemu-system-arm
IMAGE_NAME=measure IMAGE_MAIN=measure_cortex_m4.cpp \
  bash "$root/targets/cortex-m4/build-image.sh" "$out" >/dev/null
marker=$("$ARM_NM" "$out/measure.elf" | awk '$3 == "replay_marker" {print $1}')
# Workload names in marker order, from the host's copy of the same table.
names_bin=$out/workload-names
g++ -std=c++20 -I"$root" -x c++ - -o "$names_bin" <<'CPP'
#include <cstdio>
#include "targets/cortex-m4/workloads.hpp"
int main() {
  for (std::size_t w = 0; w < servopneu::replay::kWorkloadCount; ++w) {
    char name[32];
    servopneu::replay::workload_name(w, name);
    std::puts(name);
  }
}
CPP
"$names_bin" >"$out/workload-names.txt"
timeout 600 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -singlestep -d nochain,exec -D /dev/stderr \
  -kernel "$out/measure.elf" 2>&1 >/dev/null |
  awk -v m="/$marker/" -v names="$out/workload-names.txt" -v ticks=1000 '
    BEGIN { n = 0; while ((getline line < names) > 0) name[n++] = line }
    /^Trace/ { count++; if (index($0, m)) { hit[h++] = count } }
    END {
      if (h != n + 1) { print "measure-cortex-m4: expected " n + 1 " markers, saw " h; exit 1 }
      base = (hit[1] - hit[0]) / ticks
      print "| workload | ARM instructions per tick | x empty | share of 2 ms at 168 MHz |"
      print "|---|---|---|---|"
      for (i = 0; i < n; i++) {
        per = (hit[i + 1] - hit[i]) / ticks
        printf "| %s | %.0f | %.1f | %.3f %% |\n", name[i], per, per / base, per / 336000 * 100
      }
    }'
