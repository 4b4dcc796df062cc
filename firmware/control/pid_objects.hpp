#pragma once
// The pid block's parameter objects (holding 1800-): the fields of PidParams.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/pid.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<PidParams<Real>> kPidRows[] = {
    SERVOPNEU_ROW(PidParams<Real>, 0, "pid.kp", "u/m", f32, 0, dictionary::kWide, gains.kp_per_m,
                  "proportional gain"),
    SERVOPNEU_ROW(PidParams<Real>, 2, "pid.ki", "u/(m s)", f32, 0, dictionary::kWide,
                  gains.ki_per_m_s, "integral gain"),
    SERVOPNEU_ROW(PidParams<Real>, 4, "pid.kd", "u s/m", f32, 0, dictionary::kWide,
                  gains.kd_s_per_m, "derivative gain"),
    SERVOPNEU_ROW(PidParams<Real>, 6, "pid.derivative_tau", "s", f32, 0, 1, shared.derivative_tau_s,
                  "time constant of the derivative filter"),
    SERVOPNEU_ROW(PidParams<Real>, 8, "pid.derivative_source", "0 measurement, 1 estimate", i32, 0,
                  1, shared.derivative_source, "derivative of the measurement or of the estimate"),
    SERVOPNEU_ROW(PidParams<Real>, 10, "pid.anti_windup", "0 clamping, 1 back-calculation", i32, 0,
                  1, shared.anti_windup, "anti-windup method"),
    SERVOPNEU_ROW(PidParams<Real>, 12, "pid.back_calculation_gain", "1/s", f32, 0,
                  dictionary::kWide, shared.back_calculation_gain_per_s,
                  "back-calculation anti-windup gain"),
    SERVOPNEU_ROW(PidParams<Real>, 14, "pid.integral_limit", "u", f32, 0, 1, shared.integral_limit,
                  "bound of the integral term"),
    SERVOPNEU_ROW(PidParams<Real>, 16, "pid.u_min", "u", f32, -1, 1, shared.u_min,
                  "lowest command"),
    SERVOPNEU_ROW(PidParams<Real>, 18, "pid.u_max", "u", f32, -1, 1, shared.u_max,
                  "highest command"),
    SERVOPNEU_ROW(PidParams<Real>, 20, "pid.kff_v", "u s/m", f32, -dictionary::kWide,
                  dictionary::kWide, shared.kff_v_s_per_m, "velocity feedforward gain"),
    SERVOPNEU_ROW(PidParams<Real>, 22, "pid.kff_a", "u s^2/m", f32, -dictionary::kWide,
                  dictionary::kWide, shared.kff_a_s2_per_m, "acceleration feedforward gain"),
};

}  // namespace servopneu::fw::control
