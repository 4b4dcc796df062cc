#pragma once
// The second actuator kind: four 2/2 solenoid valves driven by digital outputs (the
// thesis's Darlington outputs), one bit each in the mask given to Hal::write_onoff_valves:
//   bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R.
// Extending (towards +x, the proportional valve's positive side) fills A and exhausts B,
// retracting the opposite, hold closes all four (the chambers keep their air). The masks
// the unit writes come from the modulator (firmware/drivers/onoff_modulator.hpp), which
// never connects a chamber to supply and exhaust at once.
#include <cstdint>

namespace servopneu::fw::drivers::onoff {

inline constexpr std::uint8_t p_to_a = 1u << 0;
inline constexpr std::uint8_t a_to_r = 1u << 1;
inline constexpr std::uint8_t p_to_b = 1u << 2;
inline constexpr std::uint8_t b_to_r = 1u << 3;
inline constexpr std::uint8_t extend = p_to_a | b_to_r;   // towards +x
inline constexpr std::uint8_t retract = p_to_b | a_to_r;  // towards -x
inline constexpr std::uint8_t hold = 0;

// Whether a mask opens a chamber to supply and exhaust at once (never written).
constexpr bool shorts_a_chamber(std::uint8_t mask) {
  return ((mask & p_to_a) != 0 && (mask & a_to_r) != 0) ||
         ((mask & p_to_b) != 0 && (mask & b_to_r) != 0);
}

}  // namespace servopneu::fw::drivers::onoff
