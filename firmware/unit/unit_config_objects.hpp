#pragma once
// The unit block's parameter objects (holding 1000-): the fields of UnitConfig.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/unit/unit_config.hpp"

namespace servopneu::fw::unit {
// The rows that define the safe state are bounded so that no value a client may write
// makes it unsafe (docs/plc.md "Who may write what"): the safe command may bias the spool
// by 1/16 of its travel at most (a slow drift, never a drive into an end stop). Exact in
// float32.
inline constexpr double kSafeValveCommandMax = 0.0625;

template <typename Real>
inline constexpr dictionary::Row<UnitConfig<Real>> kUnitConfigRows[] = {
    SERVOPNEU_ROW(UnitConfig<Real>, 0, "sensor_kind", "0 incr, 1 ssi, 2 fine", i32, 0, 2, sensor,
                  "position sensor the unit reads: incremental encoder, SSI absolute, or fine"),
    SERVOPNEU_ROW(UnitConfig<Real>, 2, "position_offset", "nm", i32, -2e9, 2e9, position_offset_nm,
                  "added to the sensor position to give the axis position"),
    SERVOPNEU_ROW(UnitConfig<Real>, 4, "soft_limit_min", "nm", i32, -2e9, 2e9, soft_limit_min_nm,
                  "lowest target a move may have; the unit refuses targets below it"),
    SERVOPNEU_ROW(UnitConfig<Real>, 6, "soft_limit_max", "nm", i32, -2e9, 2e9, soft_limit_max_nm,
                  "highest target a move may have; the unit refuses targets above it"),
    SERVOPNEU_ROW(UnitConfig<Real>, 8, "max_velocity", "um/s", i32, 1, 5e6, max_velocity_um_s,
                  "profile velocity used when the PLC asks for 0, and the bound of every move"),
    SERVOPNEU_ROW(UnitConfig<Real>, 10, "max_acceleration", "um/s^2", i32, 1, 1e9,
                  max_acceleration_um_s2,
                  "profile acceleration used when the PLC asks for 0, and its bound"),
    SERVOPNEU_ROW(UnitConfig<Real>, 12, "quick_stop_deceleration", "um/s^2", i32, 1, 1e9,
                  quick_stop_deceleration_um_s2, "deceleration of a quick stop (0x6085)"),
    SERVOPNEU_ROW(UnitConfig<Real>, 14, "valve_limit", "1 = full spool", f32, 0.01, 1, valve_limit,
                  "bound of |u| the laws may command"),
    SERVOPNEU_ROW(UnitConfig<Real>, 16, "safe_valve_command", "0 = closed centre", f32,
                  -kSafeValveCommandMax, kSafeValveCommandMax, safe_valve_command,
                  "valve command of the safe state (bounded so that it stays safe)"),
    SERVOPNEU_ROW(UnitConfig<Real>, 18, "quick_stop_option", "2 or 6 (0x605A)", i32, 2, 6,
                  quick_stop_option,
                  "what follows a quick stop: 2 ramp then Switch on disabled, 6 ramp then stay"),
    SERVOPNEU_ROW(UnitConfig<Real>, 20, "illegal_transitions_max", "count", i32, 0, 1e6,
                  illegal_transitions_max,
                  "illegal controlword transitions tolerated before a fault, 0 = none"),
    SERVOPNEU_ROW(UnitConfig<Real>, 22, "ssi_bad_frames_max", "consecutive frames", i32, 0, 1000,
                  ssi_bad_frames_max, "consecutive bad SSI frames tolerated before a sensor fault"),
    SERVOPNEU_ROW(UnitConfig<Real>, 24, "frozen_time", "ms, 0 = off", i32, 0, 60000, frozen_time_ms,
                  "time the position may stay still under a large valve command before a fault"),
    SERVOPNEU_ROW(UnitConfig<Real>, 26, "frozen_valve_threshold", "|u|", f32, 0.05, 1,
                  frozen_valve_threshold,
                  "valve command above which a still position counts as frozen"),
    SERVOPNEU_ROW(UnitConfig<Real>, 28, "supply_min_pressure", "Pa absolute", i32, 0, 1e6,
                  supply_min_pa, "supply pressure below which the supply counts as low"),
    SERVOPNEU_ROW(UnitConfig<Real>, 30, "supply_low_time", "ms, 0 = off", i32, 0, 60000,
                  supply_low_time_ms, "time the supply may stay low before a fault"),
    SERVOPNEU_ROW(UnitConfig<Real>, 32, "cycle_time", "us, the host's tick only", i32, 100, 100000,
                  cycle_us, "period the unit is ticked at; must equal the target's real tick"),
    SERVOPNEU_ROW(UnitConfig<Real>, 34, "deadline_tolerance", "us", i32, 0, 100000,
                  deadline_tolerance_us,
                  "lateness of a tick tolerated before it counts as a missed deadline"),
    SERVOPNEU_ROW(UnitConfig<Real>, 36, "target_reached_on_hold", "0/1", i32, 0, 1,
                  target_reached_on_hold,
                  "target reached also needs the position law's hold on the target"),
};

}  // namespace servopneu::fw::unit
