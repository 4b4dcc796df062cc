#pragma once
// The nonlinear_pid block's parameter objects (holding 1900-): the fields of NonlinearPidParams.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/nonlinear_pid.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<NonlinearPidParams<Real>> kNonlinearPidRows[] = {
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 0, "nonlinear_pid.near.kp", "u/m", f32, 0,
                  dictionary::kWide, near.kp_per_m, "gains near the target: proportional gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 2, "nonlinear_pid.near.ki", "u/(m s)", f32, 0,
                  dictionary::kWide, near.ki_per_m_s, "gains near the target: integral gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 4, "nonlinear_pid.near.kd", "u s/m", f32, 0,
                  dictionary::kWide, near.kd_s_per_m, "gains near the target: derivative gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 6, "nonlinear_pid.far.kp", "u/m", f32, 0,
                  dictionary::kWide, far.kp_per_m, "gains far from the target: proportional gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 8, "nonlinear_pid.far.ki", "u/(m s)", f32, 0,
                  dictionary::kWide, far.ki_per_m_s, "gains far from the target: integral gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 10, "nonlinear_pid.far.kd", "u s/m", f32, 0,
                  dictionary::kWide, far.kd_s_per_m, "gains far from the target: derivative gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 12, "nonlinear_pid.e_scale", "m", f32, 0,
                  dictionary::kWide, e_scale_m,
                  "error over which the gains blend from near to far"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 14, "nonlinear_pid.dead_zone", "u", f32, 0, 1,
                  dead_zone, "valve dead zone the law compensates"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 16, "nonlinear_pid.dead_zone_band", "u", f32, 0, 1,
                  dead_zone_band, "command band over which the dead-zone compensation blends in"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 18, "nonlinear_pid.derivative_tau", "s", f32, 0, 1,
                  shared.derivative_tau_s, "time constant of the derivative filter"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 20, "nonlinear_pid.derivative_source",
                  "0 measurement, 1 estimate", i32, 0, 1, shared.derivative_source,
                  "derivative of the measurement or of the estimate"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 22, "nonlinear_pid.anti_windup",
                  "0 clamping, 1 back-calculation", i32, 0, 1, shared.anti_windup,
                  "anti-windup method"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 24, "nonlinear_pid.back_calculation_gain", "1/s", f32,
                  0, dictionary::kWide, shared.back_calculation_gain_per_s,
                  "back-calculation anti-windup gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 26, "nonlinear_pid.integral_limit", "u", f32, 0, 1,
                  shared.integral_limit, "bound of the integral term"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 28, "nonlinear_pid.u_min", "u", f32, -1, 1,
                  shared.u_min, "lowest command"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 30, "nonlinear_pid.u_max", "u", f32, -1, 1,
                  shared.u_max, "highest command"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 32, "nonlinear_pid.kff_v", "u s/m", f32,
                  -dictionary::kWide, dictionary::kWide, shared.kff_v_s_per_m,
                  "velocity feedforward gain"),
    SERVOPNEU_ROW(NonlinearPidParams<Real>, 34, "nonlinear_pid.kff_a", "u s^2/m", f32,
                  -dictionary::kWide, dictionary::kWide, shared.kff_a_s2_per_m,
                  "acceleration feedforward gain"),
};

}  // namespace servopneu::fw::control
