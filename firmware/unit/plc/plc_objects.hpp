#pragma once
// The CiA 402 objects the PLC writes (holding registers 0-16, docs/plc.md), as the
// unit holds them. Defaults are what the unit uses until the PLC writes them.
#include <cstdint>

namespace servopneu::fw::unit {

inline constexpr std::int16_t kModeProfilePosition = 1;

struct PlcObjects {
  std::uint16_t controlword = 0;                          // 0x6040
  std::int16_t mode_of_operation = kModeProfilePosition;  // 0x6060
  std::int32_t target_position_nm = 0;                    // 0x607A
  std::uint32_t profile_velocity_um_s = 0;                // 0x6081, 0 = unit maximum
  std::uint32_t profile_acceleration_um_s2 = 0;           // 0x6083, 0 = unit maximum
  std::uint32_t profile_deceleration_um_s2 = 0;           // 0x6084, 0 = unit maximum
  std::uint32_t position_window_nm = 20'000;              // 0x6067: two counts of the 10 um encoder
  std::uint16_t position_window_time_ms = 20;             // 0x6068
  std::uint32_t following_error_window_nm = 20'000'000;   // 0x6065, 0 = check off
  std::uint16_t following_error_timeout_ms = 500;         // 0x6066
  std::uint16_t watchdog_ms = 0;                          // 0 = off
};

}  // namespace servopneu::fw::unit
