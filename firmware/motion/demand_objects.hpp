#pragma once
// The motion block's parameter objects (holding 1300-): the fields of DemandConfig.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/motion/demand_generator.hpp"

namespace servopneu::fw::motion {

template <typename Real>
inline constexpr dictionary::Row<DemandConfig<Real>> kDemandRows[] = {
    SERVOPNEU_ROW(DemandConfig<Real>, 0, "demand_kind", "0 step, 1 trapezoid, 2 scurve, 3 sine",
                  i32, 0, 3, kind, "shape of the demand the unit plans for a move"),
    SERVOPNEU_ROW(DemandConfig<Real>, 2, "demand_jerk_max", "m/s^3", f32, 1e-3, 1e6,
                  limits.j_max_m_s3, "jerk bound of the S-curve demand"),
    SERVOPNEU_ROW(DemandConfig<Real>, 4, "sine_amplitude", "m", f32, 0, 1, sine.amplitude_m,
                  "amplitude of the sine demand"),
    SERVOPNEU_ROW(DemandConfig<Real>, 6, "sine_frequency", "Hz", f32, 1e-3, 100, sine.frequency_hz,
                  "frequency of the sine demand"),
};

}  // namespace servopneu::fw::motion
