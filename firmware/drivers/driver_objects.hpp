#pragma once
// The drivers block's parameter objects (holding 1400-): the valve DAC's calibration
// (offsets 0-19) and the SSI reader's plausibility bounds (offsets 20-39).
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/drivers/ssi_reader.hpp"
#include "firmware/drivers/valve_dac.hpp"

namespace servopneu::fw::drivers {
// The valve's null is a calibration within 0.25 V of the nominal 5 V closed centre (a
// proportional valve's tolerance is about 0.1 V), so that no value a client may write
// makes the safe state unsafe (docs/plc.md "Who may write what"). Exact in float32.
inline constexpr double kValveNullMinV = 4.75;
inline constexpr double kValveNullMaxV = 5.25;

template <typename Real>
inline constexpr dictionary::Row<ValveDacConfig<Real>> kValveDacRows[] = {
    SERVOPNEU_ROW(ValveDacConfig<Real>, 0, "valve_null", "V", f32, kValveNullMinV, kValveNullMaxV,
                  null_v, "measured closed-centre voltage of this valve"),
    SERVOPNEU_ROW(ValveDacConfig<Real>, 2, "valve_gain", "-", f32, 0.1, 2, gain,
                  "DAC span scale: u = +-1 gives valve_null +- 5 V * gain"),
};

inline constexpr dictionary::Row<SsiConfig> kSsiRows[] = {
    SERVOPNEU_ROW(SsiConfig, 20, "ssi_min_count", "count", i32, 0, 16777215, min_count,
                  "lowest plausible SSI reading"),
    SERVOPNEU_ROW(SsiConfig, 22, "ssi_max_count", "count", i32, 0, 16777215, max_count,
                  "highest plausible SSI reading"),
    SERVOPNEU_ROW(SsiConfig, 24, "ssi_max_jump", "count/tick", i32, 1, 16777215,
                  max_jump_counts_per_tick,
                  "largest plausible change of the SSI reading in one tick"),
};

}  // namespace servopneu::fw::drivers
