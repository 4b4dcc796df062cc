#pragma once
// 12-bit chamber pressure ADC code to absolute pascal, 0-10 bar absolute full scale
// (docs/twin.md "Sensors"): p = code / 4095 * 10e5. A code above 4095 cannot come from a
// 12-bit converter and is reported invalid (wiring or driver fault).
#include <cstdint>

namespace servopneu::fw::drivers {

template <typename Real = float>
struct PressureAdc {
  static constexpr std::uint16_t kMaxCode = 4095;
  static constexpr Real kFullScalePa = Real(10e5);

  static constexpr bool valid(std::uint16_t code) { return code <= kMaxCode; }

  // Pascal absolute; an invalid code reads as full scale (never below the real pressure).
  static constexpr Real to_pa(std::uint16_t code) {
    const std::uint16_t c = code > kMaxCode ? kMaxCode : code;
    return static_cast<Real>(c) / static_cast<Real>(kMaxCode) * kFullScalePa;
  }

  static constexpr std::uint16_t to_code(Real pa) {
    if (!(pa > Real(0))) return 0;
    const Real c = pa / kFullScalePa * static_cast<Real>(kMaxCode) + Real(0.5);
    return c >= static_cast<Real>(kMaxCode) ? kMaxCode : static_cast<std::uint16_t>(c);
  }
};

}  // namespace servopneu::fw::drivers
