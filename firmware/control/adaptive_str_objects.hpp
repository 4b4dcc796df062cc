#pragma once
// The adaptive_str block's parameter objects (holding 2100-): the fields of AdaptiveStrParams.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/adaptive_str.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<AdaptiveStrParams<Real>> kAdaptiveStrRows[] = {
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 0, "adaptive_str.prior_gain", "m/s", f32,
                  -dictionary::kWide, dictionary::kWide, prior_gain_m_s,
                  "initial estimate of the axis gain (velocity per command)"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 2, "adaptive_str.prior_tau", "s", f32, 0,
                  dictionary::kWide, prior_tau_s, "initial estimate of the axis time constant"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 4, "adaptive_str.prior_load", "u", f32, -1, 1,
                  prior_load_u, "initial estimate of the load command"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 6, "adaptive_str.gain_min", "m/s", f32, 0,
                  dictionary::kWide, gain_min_m_s, "lowest axis gain the estimate may take"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 8, "adaptive_str.gain_max", "m/s", f32, 0,
                  dictionary::kWide, gain_max_m_s, "highest axis gain the estimate may take"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 10, "adaptive_str.tau_min", "s", f32, 0,
                  dictionary::kWide, tau_min_s, "lowest time constant the estimate may take"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 12, "adaptive_str.tau_max", "s", f32, 0,
                  dictionary::kWide, tau_max_s, "highest time constant the estimate may take"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 14, "adaptive_str.load_max", "u", f32, 0,
                  dictionary::kWide, load_max_u, "bound of the load estimate"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 16, "adaptive_str.position_time_constant", "s", f32, 0,
                  dictionary::kWide, position_time_constant_s,
                  "time constant of the position loop"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 18, "adaptive_str.velocity_time_constant", "s", f32, 0,
                  dictionary::kWide, velocity_time_constant_s,
                  "time constant of the velocity loop"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 20, "adaptive_str.integral_time", "s", f32, 0,
                  dictionary::kWide, integral_time_s, "integral time of the position loop"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 22, "adaptive_str.integral_limit", "m/s", f32, 0,
                  dictionary::kWide, integral_limit_m_s, "bound of the integral term"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 24, "adaptive_str.integral_band", "m", f32, 0,
                  dictionary::kWide, integral_band_m, "error band within which the integral acts"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 26, "adaptive_str.forgetting", "-", f32, 0, 1,
                  forgetting, "forgetting factor of the recursive least squares"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 28, "adaptive_str.initial_covariance", "-", f32, 0,
                  dictionary::kWide, initial_covariance,
                  "initial covariance of the recursive least squares"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 30, "adaptive_str.covariance_trace_max", "-", f32, 0,
                  dictionary::kWide, covariance_trace_max, "bound of the covariance trace"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 32, "adaptive_str.adaptation_dead_zone", "m/s", f32, 0,
                  dictionary::kWide, adaptation_dead_zone_m_s,
                  "velocity error below which the estimate does not adapt"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 34, "adaptive_str.adapt", "0/1", i32, 0, 1, adapt,
                  "adaptation on"),
    SERVOPNEU_ROW(AdaptiveStrParams<Real>, 36, "adaptive_str.u_limit", "u", f32, 0, 1, u_limit,
                  "bound of |u|"),
};

}  // namespace servopneu::fw::control
