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
