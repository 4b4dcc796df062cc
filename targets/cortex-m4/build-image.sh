#!/usr/bin/env bash
# Builds the Cortex-M4F image (STM32F405 class, 1 MiB flash / 128 KiB RAM) into OUT:
#   OUT/servopneu-m4.elf  the firmware tick replaying the recorded SSI sequence
# checks that it references no heap and no exception machinery, and prints flash and
# RAM use. Extra arguments go to the compiler (e.g. -DREPLAY_SILENT_PASSES=0).
# Exit 1 naming the tool and its package when the ARM compiler or binutils are missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
source "$root/targets/cortex-m4/flags.sh"
out=${1:?usage: build-image.sh OUT_DIR [extra compiler flags]}
shift
name=${IMAGE_NAME:-servopneu-m4}
main_source=${IMAGE_MAIN:-main_cortex_m4.cpp}  # measure_cortex_m4.cpp: instruction counts
require_tools build-image "$ARM_CXX" "$ARM_NM" "$ARM_SIZE"
mkdir -p "$out"
here=$root/targets/cortex-m4
# -fno-math-errno lets sqrtf be the VSQRT instruction; -ffp-contract=off keeps every
# float operation rounded as on the host, so that the host twin can compare closely.
"$ARM_CXX" "${ARM_CXX_FLAGS[@]}" -O2 -fno-math-errno -ffp-contract=off -I"$root" \
  -nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,-T,"$here/stm32f405.ld" \
  -Wl,-Map,"$out/$name.map" "$@" \
  "$here/startup.cpp" "$here/$main_source" -lm -o "$out/$name.elf"
# No heap, no exceptions: none of these may be linked in, not even unused.
forbidden='^(malloc|free|calloc|realloc|_sbrk|_sbrk_r|_malloc_r|_free_r|__cxa_allocate_exception|__cxa_throw|__gxx_personality_v0|_Znwj|_Znaj|_ZdlPv|_ZdaPv)$'
if "$ARM_NM" "$out/$name.elf" | awk '{print $NF}' | grep -E "$forbidden"; then
  echo "build-image: the image references heap or exception symbols (above)"
  exit 1
fi
"$ARM_SIZE" "$out/$name.elf" | tee "$out/$name.size"
read -r text data _ < <(tail -1 "$out/$name.size")
# .bss in the size report also holds the linker script's 24 KiB minimum-stack reservation.
addr() { "$ARM_NM" "$out/$name.elf" | awk -v s="$1" '$3 == s {print "0x" $1}'; }
# Static RAM: everything below the stack (.noinit, the parameter store's record, first).
static_ram=$(($(addr _ebss) - 0x20000000))
echo "build-image: flash $((text + data)) bytes of 1048576; RAM $static_ram bytes of static" \
  "data (+ 24576 reserved for the stack) of 131072"
