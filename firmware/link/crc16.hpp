#pragma once
// CRC-16/MODBUS (polynomial 0xA001 reflected, initial 0xFFFF), the check of every RTU
// frame (Modbus over serial line V1.02, 6.2.2). Sent low byte first.
#include <cstddef>
#include <cstdint>

namespace servopneu::fw::link {

// `crc` continues a CRC over data that came before (0xFFFF: a fresh start).
constexpr std::uint16_t crc16_modbus(const std::uint8_t* data, std::size_t size,
                                     std::uint16_t crc = 0xFFFF) {
  for (std::size_t i = 0; i < size; ++i) {
    crc = static_cast<std::uint16_t>(crc ^ data[i]);
    for (int bit = 0; bit < 8; ++bit) {
      crc = (crc & 1u) != 0 ? static_cast<std::uint16_t>((crc >> 1) ^ 0xA001u)
                            : static_cast<std::uint16_t>(crc >> 1);
    }
  }
  return crc;
}

}  // namespace servopneu::fw::link
