#pragma once
// ARM semihosting (the debugger or qemu -semihosting services the BKPT 0xAB trap): the
// image's only output channel, no UART driver needed under qemu.
#include <cstdint>

namespace servopneu::target {

inline std::uint32_t semihost(std::uint32_t op, const void* arg) {
  register std::uint32_t r0 asm("r0") = op;
  register const void* r1 asm("r1") = arg;
  asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
  return r0;
}

// Appends n in decimal at p (no terminator): the images' figures lines, without printf.
inline void put_decimal(char*& p, std::uint32_t n) {
  char digits[10];
  int k = 0;
  do {
    digits[k++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n != 0);
  while (k > 0) *p++ = digits[--k];
}

inline void semihost_write0(const char* text) {
  semihost(0x04, text);
}  // SYS_WRITE0

[[noreturn]] inline void semihost_exit(bool ok) {
  // SYS_EXIT with ADP_Stopped_ApplicationExit (qemu exit status 0) or RunTimeErrorUnknown.
  const std::uint32_t reason = ok ? 0x20026u : 0x20023u;
  semihost(0x18, reinterpret_cast<const void*>(reason));
  for (;;) {
  }
}

}  // namespace servopneu::target
