# Compiler and flags of the Cortex-M4F cross-build (STM32F4 class: FPv4-SP single
# precision FPU, hard-float ABI), shared by scripts/check-firmware.sh and build-image.sh.
# Sourced, not run.
ARM_CXX=${ARM_CXX:-arm-none-eabi-g++}
ARM_SIZE=${ARM_SIZE:-arm-none-eabi-size}
ARM_NM=${ARM_NM:-arm-none-eabi-nm}
ARM_OBJDUMP=${ARM_OBJDUMP:-arm-none-eabi-objdump}
ARM_ARCH_FLAGS=(-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard)
ARM_CXX_FLAGS=(-std=c++20 "${ARM_ARCH_FLAGS[@]}" -fno-exceptions -fno-rtti
  -fno-threadsafe-statics -fno-use-cxa-atexit -ffunction-sections -fdata-sections
  -Wall -Wextra -Wpedantic -Wshadow -Werror)

# The Debian package each tool comes in (scripts/install-deps.sh installs them all).
arm_tool_package() {
  case $1 in
    *g++ | *gcc) echo "gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib" ;;
    *size | *nm | *objdump) echo "binutils-arm-none-eabi" ;;
    qemu-system-arm) echo "qemu-system-arm" ;;
    mbpoll) echo "mbpoll" ;;
    *) echo "the package providing $1" ;;
  esac
}
# require_tools WHO TOOL...: exits 1 naming every missing tool and its package. A missing
# cross-compiler or qemu fails the check, it never skips it: a firmware that was not built
# for its target has not been checked.
require_tools() {
  local who=$1 tool missing=0
  shift
  for tool in "$@"; do
    if ! command -v "$tool" >/dev/null 2>&1; then
      echo "$who: FAILED: $tool not found; install $(arm_tool_package "$tool")" \
        "(bash scripts/install-deps.sh installs every tool of the cross-build)"
      missing=1
    fi
  done
  ((missing == 0)) || exit 1
}
