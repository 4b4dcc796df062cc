#pragma once
// The PLC objects of holding registers 0-16 (docs/plc.md) <-> their register image.
#include <cstdint>

#include "firmware/unit/plc/plc_objects.hpp"
#include "firmware/unit/plc/register_codec.hpp"

namespace servopneu::fw::unit::detail {

inline void encode_plc(const PlcObjects& p, std::uint16_t* r) {
  r[0] = p.controlword;
  r[1] = static_cast<std::uint16_t>(p.mode_of_operation);
  put_i32(r + 2, p.target_position_nm);
  put_u32(r + 4, p.profile_velocity_um_s);
  put_u32(r + 6, p.profile_acceleration_um_s2);
  put_u32(r + 8, p.profile_deceleration_um_s2);
  put_u32(r + 10, p.position_window_nm);
  r[12] = p.position_window_time_ms;
  put_u32(r + 13, p.following_error_window_nm);
  r[15] = p.following_error_timeout_ms;
  r[16] = p.watchdog_ms;
}

inline bool decode_plc(const std::uint16_t* r, PlcObjects& p) {
  p.controlword = r[0];
  p.mode_of_operation = static_cast<std::int16_t>(r[1]);
  p.target_position_nm = get_i32(r + 2);
  p.profile_velocity_um_s = get_u32(r + 4);
  p.profile_acceleration_um_s2 = get_u32(r + 6);
  p.profile_deceleration_um_s2 = get_u32(r + 8);
  p.position_window_nm = get_u32(r + 10);
  p.position_window_time_ms = r[12];
  p.following_error_window_nm = get_u32(r + 13);
  p.following_error_timeout_ms = r[15];
  p.watchdog_ms = r[16];
  // Profile values above int32 would overflow the unit's signed arithmetic.
  constexpr std::uint32_t kMax = 0x7FFFFFFFu;
  return p.mode_of_operation == kModeProfilePosition && p.profile_velocity_um_s <= kMax &&
         p.profile_acceleration_um_s2 <= kMax && p.profile_deceleration_um_s2 <= kMax &&
         p.position_window_nm <= kMax && p.following_error_window_nm <= kMax;
}

}  // namespace servopneu::fw::unit::detail
