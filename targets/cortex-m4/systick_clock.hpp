#pragma once
// The image's microsecond clock: the Cortex-M SysTick on the processor clock (168 MHz),
// free-running over its 24 bits and extended in software. now_cycles() must be called at
// least once per wrap (2^24 cycles, 99.9 ms at 168 MHz); the polled main loop calls it far
// more often. Under qemu the SysTick follows the emulator's virtual clock; with
// -icount shift=0 that clock advances 1 ns per executed instruction, so that
// cycles * 1000 / 168 counts the instructions of what was timed (the figures of
// run-qemu-unit.sh).
#include <cstdint>

namespace servopneu::target {

class SysTickClock {
 public:
  static constexpr std::uint32_t kCpuHz = 168'000'000u;

  SysTickClock() {
    reg(kRvr) = kMask;
    reg(kCvr) = 0;
    reg(kCsr) = kEnable | kProcessorClock;
    last_ = reg(kCvr) & kMask;
  }

  // Cycles since start, 64 bits.
  std::uint64_t now_cycles() {
    const std::uint32_t v = reg(kCvr) & kMask;
    cycles_ += (last_ - v) & kMask;  // a down-counter
    last_ = v;
    return cycles_;
  }
  std::uint32_t now_us() {
    return static_cast<std::uint32_t>(now_cycles() / (kCpuHz / 1'000'000u));
  }

 private:
  static constexpr std::uintptr_t kCsr = 0xE000E010u, kRvr = 0xE000E014u, kCvr = 0xE000E018u;
  static constexpr std::uint32_t kMask = 0x00FFFFFFu;
  static constexpr std::uint32_t kEnable = 1u << 0, kProcessorClock = 1u << 2;
  static volatile std::uint32_t& reg(std::uintptr_t a) {
    return *reinterpret_cast<volatile std::uint32_t*>(a);
  }

  std::uint64_t cycles_ = 0;
  std::uint32_t last_ = 0;
};

}  // namespace servopneu::target
