#pragma once
// The CiA 402 objects the PLC writes (holding registers 0-17, docs/plc.md), as the unit
// holds them, and their dictionary rows. Defaults are what the unit uses until the PLC
// writes them. A new PLC object is one field and one row of kPlcObjects (at the next free
// offset of the plc block); the register map, docs/plc.md and the golden address list
// walk the rows.
#include <cstddef>
#include <cstdint>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"

namespace servopneu::fw::unit {

// Modes of operation (0x6060): CiA 402's Profile Position and Homing, and three
// manufacturer-specific modes (the standard reserves the negative values for them): the
// unit's commissioning routine (docs/commissioning.md), record select, which runs the
// position records (docs/plc.md "Position records"), and force mode, an approach and then
// a force held from the chamber pressures (docs/plc.md "Force mode": why not profile
// torque, 4). Every other value is refused.
inline constexpr std::int16_t kModeProfilePosition = 1;
inline constexpr std::int16_t kModeHoming = 6;
inline constexpr std::int16_t kModeCommissioning = -1;
inline constexpr std::int16_t kModeRecords = -2;
inline constexpr std::int16_t kModeForce = -3;

constexpr bool mode_supported(double mode) {
  return mode == kModeProfilePosition || mode == kModeHoming || mode == kModeCommissioning ||
         mode == kModeRecords || mode == kModeForce;
}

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
  std::uint16_t record_number = 1;                        // mode -2: the record bit 4 starts
};

// One PLC object: its description, and its value as a number (exact in a double for every
// 16- and 32-bit type). `set` takes a value already checked against [min, max] and, for an
// object whose range has holes, against `allowed`.
struct PlcObjectRow {
  dictionary::ObjectInfo object;
  double (*get)(const PlcObjects&);
  void (*set)(PlcObjects&, double);
  bool (*allowed)(double) = nullptr;
};

namespace detail {
inline constexpr PlcObjects kPlcDefaults{};
// Profile values above int32 would overflow the unit's signed arithmetic.
inline constexpr double kMaxI32 = 2147483647.0;

constexpr dictionary::ObjectInfo plc_object(std::uint16_t offset, const char* name,
                                            dictionary::ObjectType type, const char* unit,
                                            double min, double max, double default_value,
                                            const char* doc) {
  return {dictionary::RegisterSpace::holding,
          static_cast<std::uint16_t>(dictionary::holding::kPlcObjects.first + offset),
          name,
          type,
          unit,
          dictionary::Access::read_write,
          min,
          max,
          default_value,
          doc};
}
}  // namespace detail

inline constexpr PlcObjectRow kPlcObjects[] = {
    {detail::plc_object(0, "controlword", dictionary::ObjectType::u16, "", 0, 65535,
                        detail::kPlcDefaults.controlword,
                        "0x6040: the CiA 402 commands and Profile Position bits"),
     [](const PlcObjects& p) { return double(p.controlword); },
     [](PlcObjects& p, double v) { p.controlword = static_cast<std::uint16_t>(v); }},
    {detail::plc_object(1, "mode_of_operation", dictionary::ObjectType::i16, "", kModeForce,
                        kModeHoming, detail::kPlcDefaults.mode_of_operation,
                        "0x6060: 1 = Profile Position, 6 = Homing, -1 = commissioning, -2 = "
                        "record select, -3 = force mode (others refused)"),
     [](const PlcObjects& p) { return double(p.mode_of_operation); },
     [](PlcObjects& p, double v) { p.mode_of_operation = static_cast<std::int16_t>(v); },
     &mode_supported},
    {detail::plc_object(2, "target_position", dictionary::ObjectType::i32, "nm", -2147483648.0,
                        detail::kMaxI32, detail::kPlcDefaults.target_position_nm,
                        "0x607A: target of the next set-point (absolute, or relative with bit 6)"),
     [](const PlcObjects& p) { return double(p.target_position_nm); },
     [](PlcObjects& p, double v) { p.target_position_nm = static_cast<std::int32_t>(v); }},
    {detail::plc_object(4, "profile_velocity", dictionary::ObjectType::u32, "um/s", 0,
                        detail::kMaxI32, detail::kPlcDefaults.profile_velocity_um_s,
                        "0x6081: 0 or above the unit's max_velocity = max_velocity"),
     [](const PlcObjects& p) { return double(p.profile_velocity_um_s); },
     [](PlcObjects& p, double v) { p.profile_velocity_um_s = static_cast<std::uint32_t>(v); }},
    {detail::plc_object(6, "profile_acceleration", dictionary::ObjectType::u32, "um/s^2", 0,
                        detail::kMaxI32, detail::kPlcDefaults.profile_acceleration_um_s2,
                        "0x6083: 0 or above the unit's max_acceleration = max_acceleration"),
     [](const PlcObjects& p) { return double(p.profile_acceleration_um_s2); },
     [](PlcObjects& p, double v) { p.profile_acceleration_um_s2 = static_cast<std::uint32_t>(v); }},
    {detail::plc_object(8, "profile_deceleration", dictionary::ObjectType::u32, "um/s^2", 0,
                        detail::kMaxI32, detail::kPlcDefaults.profile_deceleration_um_s2,
                        "0x6084: 0 or above the unit's max_acceleration = max_acceleration"),
     [](const PlcObjects& p) { return double(p.profile_deceleration_um_s2); },
     [](PlcObjects& p, double v) { p.profile_deceleration_um_s2 = static_cast<std::uint32_t>(v); }},
    {detail::plc_object(10, "position_window", dictionary::ObjectType::u32, "nm", 0,
                        detail::kMaxI32, detail::kPlcDefaults.position_window_nm,
                        "0x6067: |target - position| that counts as reached"),
     [](const PlcObjects& p) { return double(p.position_window_nm); },
     [](PlcObjects& p, double v) { p.position_window_nm = static_cast<std::uint32_t>(v); }},
    {detail::plc_object(12, "position_window_time", dictionary::ObjectType::u16, "ms", 0, 65535,
                        detail::kPlcDefaults.position_window_time_ms,
                        "0x6068: time inside the window before target reached (bit 10)"),
     [](const PlcObjects& p) { return double(p.position_window_time_ms); },
     [](PlcObjects& p, double v) { p.position_window_time_ms = static_cast<std::uint16_t>(v); }},
    {detail::plc_object(13, "following_error_window", dictionary::ObjectType::u32, "nm", 0,
                        detail::kMaxI32, detail::kPlcDefaults.following_error_window_nm,
                        "0x6065: |demand - position| allowed; 0 = check off"),
     [](const PlcObjects& p) { return double(p.following_error_window_nm); },
     [](PlcObjects& p, double v) { p.following_error_window_nm = static_cast<std::uint32_t>(v); }},
    {detail::plc_object(15, "following_error_timeout", dictionary::ObjectType::u16, "ms", 0, 65535,
                        detail::kPlcDefaults.following_error_timeout_ms,
                        "0x6066: time beyond the window before fault 0x8611"),
     [](const PlcObjects& p) { return double(p.following_error_timeout_ms); },
     [](PlcObjects& p, double v) { p.following_error_timeout_ms = static_cast<std::uint16_t>(v); }},
    {detail::plc_object(16, "watchdog", dictionary::ObjectType::u16, "ms", 0, 65535,
                        detail::kPlcDefaults.watchdog_ms,
                        "communication watchdog while Operation enabled; 0 = off (page "
                        "not locked out)"),
     [](const PlcObjects& p) { return double(p.watchdog_ms); },
     [](PlcObjects& p, double v) { p.watchdog_ms = static_cast<std::uint16_t>(v); }},
    {detail::plc_object(17, "record_number", dictionary::ObjectType::u16, "", 1, 64,
                        detail::kPlcDefaults.record_number,
                        "mode -2: the position record (1-64) controlword bit 4 starts"),
     [](const PlcObjects& p) { return double(p.record_number); },
     [](PlcObjects& p, double v) { p.record_number = static_cast<std::uint16_t>(v); }},
};

inline constexpr std::size_t kPlcObjectCount = sizeof kPlcObjects / sizeof kPlcObjects[0];

}  // namespace servopneu::fw::unit
