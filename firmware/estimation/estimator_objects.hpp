#pragma once
// The estimator block's parameter objects (holding 1200-): the fields of EstimatorConfig.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/estimation/estimator.hpp"

namespace servopneu::fw::estimation {

template <typename Real>
inline constexpr dictionary::Row<EstimatorConfig<Real>> kEstimatorRows[] = {
    SERVOPNEU_ROW(EstimatorConfig<Real>, 0, "estimator_kind", "0 bd, 1 levant, 2 abg, 3 kalman",
                  i32, 0, 3, kind, "velocity and acceleration estimator"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 2, "levant_lipschitz", "m/s^3", f32, 1e-3, 1e7,
                  levant.lipschitz_m_s3,
                  "Levant differentiator: bound of the third derivative of the position"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 4, "levant_lambda0", "-", f32, 0.01, 100, levant.lambda0,
                  "Levant differentiator: first-order gain"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 6, "levant_lambda1", "-", f32, 0.01, 100, levant.lambda1,
                  "Levant differentiator: second-order gain"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 8, "levant_lambda2", "-", f32, 0.01, 100, levant.lambda2,
                  "Levant differentiator: third-order gain"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 10, "abg_theta", "0..0.999", f32, 0, 0.999,
                  alpha_beta_gamma.theta,
                  "alpha-beta-gamma filter: discount factor (higher = smoother, slower)"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 12, "kalman_jerk_psd", "m^2/s^5", f32, 1e-6, 1e9,
                  kalman.jerk_psd_m2_s5,
                  "Kalman filter: power spectral density of the jerk (process noise)"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 14, "kalman_quantum", "m", f32, 1e-10, 1e-2,
                  kalman.quantum_m, "Kalman filter: sensor quantum (measurement noise)"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 16, "kalman_initial_v_std", "m/s", f32, 1e-6, 100,
                  kalman.initial_v_std_m_s,
                  "Kalman filter: initial standard deviation of the velocity"),
    SERVOPNEU_ROW(EstimatorConfig<Real>, 18, "kalman_initial_a_std", "m/s^2", f32, 1e-6, 1e4,
                  kalman.initial_a_std_m_s2,
                  "Kalman filter: initial standard deviation of the acceleration"),
};

}  // namespace servopneu::fw::estimation
