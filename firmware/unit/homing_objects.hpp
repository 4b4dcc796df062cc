#pragma once
// Homing (CiA 402 mode 6, docs/plc.md "Homing"): the method, the offset and the search's
// profile and stop detection, one parameter set like every other (holding 3500-, the
// homing block: readable, writable outside Operation enabled, saved and restored with
// holding 100, so the homing offset persists with the parameter set). Each row's offset is
// permanent: append new rows at the end, never renumber.
#include <cstdint>

#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::unit {

// Homing methods (0x6098). 37 is CiA 402's "current position = home"; the fixed-stop
// methods are manufacturer-specific (the standard leaves the negative numbers to the
// manufacturer; -17/-18 are the numbers Festo's drives use for the same thing): move
// slowly with a low valve command towards the stop until the piston stands still against
// it, then the position there is the homing offset.
inline constexpr std::int32_t kHomingCurrentPosition = 37;
inline constexpr std::int32_t kHomingFixedStopNegative = -17;  // towards smaller positions
inline constexpr std::int32_t kHomingFixedStopPositive = -18;  // towards larger positions

constexpr bool homing_method_supported(std::int32_t method) {
  return method == kHomingCurrentPosition || method == kHomingFixedStopNegative ||
         method == kHomingFixedStopPositive;
}

struct HomingParams {
  std::int32_t method = kHomingCurrentPosition;
  // The position the home gets (0x607C): after homing, position := offset there.
  std::int32_t offset_nm = 0;
  // The search towards a fixed stop: slow enough that the piston hits the stop gently.
  std::int32_t search_velocity_um_s = 10'000;
  std::int32_t acceleration_um_s2 = 100'000;
  // The valve command's bound while searching: the push against the stop stays low, and
  // the law's wish beyond it (the command saturated), or the demand stop_lag ahead, is
  // half of what "at the stop" means.
  float stop_command = 0.3f;
  // The other half: slower than this for stop_time.
  std::int32_t stop_speed_um_s = 2'000;
  std::int32_t stop_time_ms = 300;
  // The farthest the search may go from where it started before it ends in a homing
  // error (statusword bit 13): a missing stop never drives the piston far.
  std::int32_t travel_nm = 500'000'000;
  // 1: absolute moves (Profile Position and records) fault with 0xFF10 until homed. The
  // default 0 keeps the power-up position frame (docs/plc.md "Homing": why).
  std::int32_t required = 0;
  // The other sign of pushing against the stop: the demand ahead of the still piston by
  // this much. A law that pushes with the chamber pressures (the product law: at the stop
  // one chamber is at supply, the other exhausted) needs only a small valve command to
  // hold them there, so its command never reaches the bound.
  std::int32_t stop_lag_nm = 2'000'000;
};

constexpr bool valid(const HomingParams& p) {
  return homing_method_supported(p.method);
}

inline constexpr dictionary::Row<HomingParams> kHomingRows[] = {
    SERVOPNEU_ROW(HomingParams, 0, "homing.method", "37, -17 or -18 (0x6098)", i32, -18, 37, method,
                  "37 current position = home; -17 fixed stop in the negative direction, -18 "
                  "in the positive direction"),
    SERVOPNEU_ROW(HomingParams, 2, "homing.offset", "nm", i32, -2e9, 2e9, offset_nm,
                  "position the home gets (0x607C): after homing, position := offset"),
    SERVOPNEU_ROW(HomingParams, 4, "homing.search_velocity", "um/s", i32, 1, 1e6,
                  search_velocity_um_s, "speed of the search towards a fixed stop (0x6099)"),
    SERVOPNEU_ROW(HomingParams, 6, "homing.acceleration", "um/s^2", i32, 1, 1e9, acceleration_um_s2,
                  "acceleration of the search (0x609A)"),
    SERVOPNEU_ROW(HomingParams, 8, "homing.stop_command", "1 = full spool", f32, 0.01, 1,
                  stop_command,
                  "bound of the valve command while searching; at the stop the law's command "
                  "saturates there"),
    SERVOPNEU_ROW(HomingParams, 10, "homing.stop_speed", "um/s", i32, 1, 1e6, stop_speed_um_s,
                  "below this speed with the command saturated the piston counts as stopped"),
    SERVOPNEU_ROW(HomingParams, 12, "homing.stop_time", "ms", i32, 10, 60000, stop_time_ms,
                  "time stopped against the stop before the home is set"),
    SERVOPNEU_ROW(HomingParams, 14, "homing.travel", "nm", i32, 1000, 2e9, travel_nm,
                  "farthest the search may go from its start; beyond: homing error (bit 13)"),
    SERVOPNEU_ROW(HomingParams, 16, "homing.required", "0/1", i32, 0, 1, required,
                  "1: absolute moves fault with 0xFF10 until the unit is homed"),
    SERVOPNEU_ROW(HomingParams, 18, "homing.stop_lag", "nm", i32, 1000, 1e9, stop_lag_nm,
                  "or the demand this far ahead of the still piston: it pushes on the stop"),
};

}  // namespace servopneu::fw::unit
