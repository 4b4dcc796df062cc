#pragma once
// Gray <-> binary for the absolute transducer's SSI frame (one bit changes per count, so
// a frame latched mid-change is off by one count at most).
#include <cstdint>

namespace servopneu::fw::drivers {

constexpr std::uint32_t gray_to_binary(std::uint32_t gray) {
  gray ^= gray >> 16;
  gray ^= gray >> 8;
  gray ^= gray >> 4;
  gray ^= gray >> 2;
  gray ^= gray >> 1;
  return gray;
}

constexpr std::uint32_t binary_to_gray(std::uint32_t binary) {
  return binary ^ (binary >> 1);
}

}  // namespace servopneu::fw::drivers
