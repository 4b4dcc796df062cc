#pragma once
// 32-bit values on 16-bit Modbus registers: high word at the lower address
// (docs/plc.md "Conventions"). float32 is IEEE 754 single, same word order.
// __builtin_bit_cast (GCC, Clang) is what std::bit_cast is built on; <bit> and <cstring>
// are outside the firmware's header set.
#include <cstdint>

namespace servopneu::fw::unit {

inline void put_u32(std::uint16_t* regs, std::uint32_t value) {
  regs[0] = static_cast<std::uint16_t>(value >> 16);
  regs[1] = static_cast<std::uint16_t>(value & 0xFFFFu);
}
inline std::uint32_t get_u32(const std::uint16_t* regs) {
  return (std::uint32_t{regs[0]} << 16) | std::uint32_t{regs[1]};
}
inline void put_i32(std::uint16_t* regs, std::int32_t value) {
  put_u32(regs, static_cast<std::uint32_t>(value));
}
inline std::int32_t get_i32(const std::uint16_t* regs) {
  return static_cast<std::int32_t>(get_u32(regs));
}
inline void put_f32(std::uint16_t* regs, float value) {
  put_u32(regs, __builtin_bit_cast(std::uint32_t, value));
}
inline float get_f32(const std::uint16_t* regs) {
  return __builtin_bit_cast(float, get_u32(regs));
}

}  // namespace servopneu::fw::unit
