#!/usr/bin/env bash
# Builds the unit image (main_unit.cpp) and runs one check of qemu_unit.py on it under
# qemu with the twin's end of the sensor link (BRIDGE, built by CMake as
# firmware_twin_bridge): parameters (mbpoll and pymodbus over RTU on the pty), move (a
# PLC move through the emulated MCU with the twin in the loop, compared with the host build
# of the same unit), figures (the move under -icount: instructions per tick).
# Exit 1, naming the tool and its package, without the ARM compiler or qemu (never skipped).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
mode=${1:?usage: run-qemu-unit.sh parameters|move|figures OUT_DIR BRIDGE}
out=${2:?usage: run-qemu-unit.sh parameters|move|figures OUT_DIR BRIDGE}
bridge=${3:?usage: run-qemu-unit.sh parameters|move|figures OUT_DIR BRIDGE}
source "$root/targets/cortex-m4/flags.sh"
require_tools run-qemu-unit "$ARM_CXX" "$ARM_NM" "$ARM_SIZE" qemu-system-arm mbpoll
mkdir -p "$out"
# qemu hands pty bytes over with main-loop latency; under icount (figures) the line's own
# 19200-baud silences hold (main_unit.cpp, RTU_TIMING_BAUD).
timing=()
[[ $mode == figures ]] || timing=(-DRTU_TIMING_BAUD=1200)
IMAGE_NAME=servopneu-unit IMAGE_MAIN=main_unit.cpp \
  bash "$root/targets/cortex-m4/build-image.sh" "$out" "${timing[@]}"
timeout 900 /usr/bin/python3 "$root/targets/cortex-m4/qemu_unit.py" "$mode" \
  "$out/servopneu-unit.elf" "$bridge" "$out"
