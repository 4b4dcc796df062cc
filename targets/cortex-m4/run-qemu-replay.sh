#!/usr/bin/env bash
# Builds the Cortex-M4 image, runs it under qemu (netduinoplus2: an STM32F405, Cortex-M4F)
# with semihosting, and compares its per-tick output with the host build of the same
# replay (HOST_REPLAY, built by CMake as firmware_replay_host).
# Exit 0: same outputs; 1: they differ, something failed, or the ARM compiler or
# qemu-system-arm is missing (named with its package; never skipped).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
out=${1:?usage: run-qemu-replay.sh OUT_DIR HOST_REPLAY}
host_replay=${2:?usage: run-qemu-replay.sh OUT_DIR HOST_REPLAY}
source "$root/targets/cortex-m4/flags.sh"
require_tools run-qemu-replay "$ARM_CXX" "$ARM_NM" "$ARM_SIZE" qemu-system-arm
mkdir -p "$out"
bash "$root/targets/cortex-m4/build-image.sh" "$out"
rm -f "$out/target.txt"
timeout 120 qemu-system-arm -M netduinoplus2 -nographic -monitor none -serial none \
  -chardev file,id=semihosting,path="$out/target.txt" \
  -semihosting-config enable=on,target=native,chardev=semihosting \
  -kernel "$out/servopneu-m4.elf"
"$host_replay" >"$out/host.txt"
/usr/bin/python3 "$root/targets/cortex-m4/compare_replay.py" "$out/host.txt" "$out/target.txt"
