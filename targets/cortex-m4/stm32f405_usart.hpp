#pragma once
// Polled driver of the STM32F405's USART1/USART2 (reference manual RM0090, 30.6), as
// qemu's netduinoplus2 emulates them (hw/char/stm32f2xx_usart.c: SR, DR, BRR, CR1; the
// first -serial is USART1, the second USART2). No interrupts: the main loop polls RXNE
// faster than a character arrives (qemu hands the next byte over once DR was read).
// The pins' alternate functions and the 168 MHz PLL are a board's setup, not modelled by
// qemu (its RCC and GPIO are unimplemented devices that ignore writes), and left out.
#include <cstddef>
#include <cstdint>

namespace servopneu::target {

struct UsartPort {
  std::uintptr_t base;
  std::uint32_t rcc_enable_offset;  // RCC APB2ENR (0x44) or APB1ENR (0x40)
  std::uint32_t rcc_enable_bit;
  std::uint32_t bus_hz;  // the APB clock behind the baud rate divider at 168 MHz
};
inline constexpr UsartPort kUsart1{0x40011000u, 0x44u, 1u << 4, 84'000'000u};
inline constexpr UsartPort kUsart2{0x40004400u, 0x40u, 1u << 17, 42'000'000u};

class Usart {
 public:
  // 8 data bits, no parity, one or two stop bits. Modbus RTU wants 11 bits a character:
  // 8E1 or, without parity, 8N2; 8N2 it is here, since a Linux pty (qemu's -chardev pty)
  // refuses a parity setting (tcsetattr EINVAL), so the host's master could not ask for 8E1.
  Usart(const UsartPort& port, std::uint32_t baud, bool two_stop_bits) : base_(port.base) {
    reg(kRccBase, port.rcc_enable_offset) |= port.rcc_enable_bit;
    reg(base_, kBrr) = (port.bus_hz + baud / 2) / baud;  // 16x oversampling: mantissa.fraction
    reg(base_, kCr2) = two_stop_bits ? kCr2TwoStop : 0u;
    reg(base_, kCr1) = kCr1Ue | kCr1Te | kCr1Re;
  }

  bool readable() const { return (reg(base_, kSr) & kSrRxne) != 0; }
  // Only after readable().
  std::uint8_t read() const { return static_cast<std::uint8_t>(reg(base_, kDr) & 0xFFu); }
  void write(std::uint8_t byte) const {
    while ((reg(base_, kSr) & kSrTxe) == 0) {
    }
    reg(base_, kDr) = byte;
  }
  void write(const std::uint8_t* data, std::size_t size) const {
    for (std::size_t i = 0; i < size; ++i) write(data[i]);
  }

 private:
  static constexpr std::uintptr_t kRccBase = 0x40023800u;
  static constexpr std::uint32_t kSr = 0x00, kDr = 0x04, kBrr = 0x08, kCr1 = 0x0C, kCr2 = 0x10;
  static constexpr std::uint32_t kSrRxne = 1u << 5, kSrTxe = 1u << 7;
  static constexpr std::uint32_t kCr1Ue = 1u << 13, kCr1Te = 1u << 3, kCr1Re = 1u << 2;
  static constexpr std::uint32_t kCr2TwoStop = 2u << 12;  // STOP[1:0] = 10

  static volatile std::uint32_t& reg(std::uintptr_t base, std::uint32_t offset) {
    return *reinterpret_cast<volatile std::uint32_t*>(base + offset);
  }

  std::uintptr_t base_;
};

}  // namespace servopneu::target
