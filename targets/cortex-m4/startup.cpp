// Reset and vector table for the STM32F4-class Cortex-M4F: enable the FPU before any
// float instruction, copy .data, zero .bss, run the static constructors, call
// firmware_main, and
// leave through semihosting (under qemu the exit ends the emulator).
#include <cstdint>

#include "targets/cortex-m4/semihosting.hpp"

extern "C" {
extern std::uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _estack;
extern void (*__init_array_start[])();
extern void (*__init_array_end[])();
void Reset_Handler();
[[noreturn]] void start_c();
}
// The image's entry after startup (C++ forbids calling main itself).
int firmware_main();
extern "C" {}

namespace {

[[noreturn]] void fault_handler() {
  servopneu::target::semihost_exit(false);
}

using Vector = void (*)();

}  // namespace

// Core exceptions only: the firmware tick is polled, no peripheral interrupt is used.
extern "C" __attribute__((section(".isr_vector"), used)) const Vector g_vectors[16] = {
    reinterpret_cast<Vector>(&_estack),
    Reset_Handler,
    fault_handler,  // NMI
    fault_handler,  // HardFault
    fault_handler,  // MemManage
    fault_handler,  // BusFault
    fault_handler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    fault_handler,  // SVCall
    fault_handler,  // DebugMon
    nullptr,
    fault_handler,  // PendSV
    fault_handler,  // SysTick
};

// Naked so that the compiler cannot touch an FP register before CPACR grants CP10/CP11.
extern "C" __attribute__((naked, noreturn)) void Reset_Handler() {
  asm volatile(
      "ldr r0, =0xE000ED88\n"
      "ldr r1, [r0]\n"
      "orr r1, r1, #(0xF << 20)\n"
      "str r1, [r0]\n"
      "dsb\n"
      "isb\n"
      "b start_c\n");
}

namespace servopneu::target {
inline constexpr std::uint32_t kStackPaint = 0x57A0C0DEu;

// Bytes of stack ever used since start_c painted it (high-water mark).
std::uint32_t stack_high_water_bytes() {
  const std::uint32_t* p = &_ebss;
  while (p < &_estack && *p == kStackPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&_estack) -
                                    reinterpret_cast<std::uintptr_t>(p));
}
}  // namespace servopneu::target

extern "C" [[noreturn]] void start_c() {
  const std::uint32_t* src = &_sidata;
  for (std::uint32_t* dst = &_sdata; dst < &_edata;) *dst++ = *src++;
  for (std::uint32_t* dst = &_sbss; dst < &_ebss;) *dst++ = 0;
  // Paint the free stack up to a little below the present frame, to measure its use.
  std::uintptr_t sp;
  asm volatile("mov %0, sp" : "=r"(sp));
  auto* const limit = reinterpret_cast<std::uint32_t*>(sp - 64);
  for (std::uint32_t* p = &_ebss; p < limit; ++p) *p = servopneu::target::kStackPaint;
  for (auto* f = __init_array_start; f < __init_array_end; ++f) (*f)();
  const int rc = firmware_main();
  servopneu::target::semihost_exit(rc == 0);
}
