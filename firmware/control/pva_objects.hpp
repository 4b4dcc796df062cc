#pragma once
// The pva block's parameter objects (holding 2000-): the fields of PvaParams.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/pva.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<PvaParams<Real>> kPvaRows[] = {
    SERVOPNEU_ROW(PvaParams<Real>, 0, "pva.kp", "u/m", f32, -dictionary::kWide, dictionary::kWide,
                  kp_per_m, "position gain"),
    SERVOPNEU_ROW(PvaParams<Real>, 2, "pva.kv", "u s/m", f32, -dictionary::kWide, dictionary::kWide,
                  kv_s_per_m, "velocity gain"),
    SERVOPNEU_ROW(PvaParams<Real>, 4, "pva.ka", "u s^2/m", f32, -dictionary::kWide,
                  dictionary::kWide, ka_s2_per_m, "acceleration gain"),
    SERVOPNEU_ROW(PvaParams<Real>, 6, "pva.kff_v", "u s/m", f32, -dictionary::kWide,
                  dictionary::kWide, kff_v_s_per_m, "velocity feedforward gain"),
    SERVOPNEU_ROW(PvaParams<Real>, 8, "pva.kff_a", "u s^2/m", f32, -dictionary::kWide,
                  dictionary::kWide, kff_a_s2_per_m, "acceleration feedforward gain"),
    SERVOPNEU_ROW(PvaParams<Real>, 10, "pva.dead_zone", "u", f32, 0, 1, dead_zone,
                  "valve dead zone the law compensates"),
    SERVOPNEU_ROW(PvaParams<Real>, 12, "pva.dead_zone_band", "u", f32, 0, 1, dead_zone_band,
                  "command band over which the dead-zone compensation blends in"),
    SERVOPNEU_ROW(PvaParams<Real>, 14, "pva.u_limit", "u", f32, 0, 1, u_limit, "bound of |u|"),
};

}  // namespace servopneu::fw::control
