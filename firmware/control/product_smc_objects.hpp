#pragma once
// The product_smc block's parameter objects (holding 2500-): the fields of ProductSmcParams.
// A new parameter of the product law is one row appended here.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/product_smc.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<ProductSmcParams<Real>> kProductSmcRows[] = {
    SERVOPNEU_ROW(ProductSmcParams<Real>, 26, "product_smc.schedule.enabled", "0/1", i32, 0, 1,
                  schedule.enabled, "gain schedule by the air-spring frequency on"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 28, "product_smc.schedule.bandwidth_ratio", "lambda/w_n",
                  f32, 0, 10, schedule.bandwidth_ratio,
                  "surface slope as a fraction of the air-spring frequency"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 30, "product_smc.schedule.lambda_min", "1/s", f32, 0,
                  dictionary::kWide, schedule.lambda_min_per_s, "lowest scheduled surface slope"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 32, "product_smc.schedule.lambda_max", "1/s", f32, 0,
                  dictionary::kWide, schedule.lambda_max_per_s, "highest scheduled surface slope"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 34, "product_smc.schedule.damping_ratio", "-", f32, 0, 10,
                  schedule.damping_ratio, "damping ratio of the scheduled surface"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 36, "product_smc.endgame.enabled", "0/1", i32, 0, 1,
                  endgame.enabled, "end-game (hold near the target) on"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 38, "product_smc.endgame.count", "m", f32, 0, 0.01,
                  endgame.count_m, "sensor count the end-game counts in"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 40, "product_smc.endgame.hold_enter", "counts", f32, 0,
                  dictionary::kWide, endgame.hold_enter_counts,
                  "error in counts within which the hold starts"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 42, "product_smc.endgame.hold_exit", "counts", f32, 0,
                  dictionary::kWide, endgame.hold_exit_counts,
                  "error in counts beyond which the hold ends"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 44, "product_smc.endgame.accept", "counts", f32, 0,
                  dictionary::kWide, endgame.accept_counts, "error in counts accepted as arrived"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 46, "product_smc.endgame.accept_time", "s", f32, 0, 100,
                  endgame.accept_time_s, "time within accept before the hold"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 48, "product_smc.endgame.rest_speed", "m/s", f32, 0, 10,
                  endgame.rest_speed_m_s, "speed below which the axis counts as at rest"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 50, "product_smc.endgame.near_band", "m", f32, 0, 10,
                  endgame.near_band_m, "error within which the creep acts"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 52, "product_smc.endgame.creep_rate", "u/s", f32, 0, 1e3,
                  endgame.creep_rate_per_s, "rate at which the creep command grows"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 54, "product_smc.endgame.creep_max", "u", f32, 0, 1,
                  endgame.creep_max, "bound of the creep command"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 56, "product_smc.feedforward", "0/1", i32, 0, 1,
                  feedforward, "model feedforward on"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 58, "product_smc.reaching_gain", "-", f32, 0,
                  dictionary::kWide, reaching_gain,
                  "gain of the speed loop on the sliding variable"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 60, "product_smc.approach_speed", "m/s", f32, 0, 100,
                  approach_speed_m_s, "bound of the speed the surface asks for"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 62, "product_smc.filter_theta", "0..0.999", f32, 0, 0.999,
                  filter_theta, "discount of the state filter (higher = smoother, slower)"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 64, "product_smc.overlap_scale", "-", f32, 0, 2,
                  overlap_scale, "spool overlap compensation as a multiple of the model's overlap"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 66, "product_smc.overlap_band", "u", f32, 0, 1,
                  overlap_band, "command band over which the overlap compensation blends in"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 68, "product_smc.u_max", "u", f32, 0, 1, u_max,
                  "bound of |u|"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 72, "product_smc.friction_speed", "m/s", f32, 0, 10,
                  friction_speed_m_s, "speed over which the friction compensation blends in"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 74, "product_smc.endgame.stop_lead", "s", f32, 0, 1,
                  endgame.stop_lead_s,
                  "time ahead of the target at which the end-game stops the move"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 76, "product_smc.reaching_bandwidth", "rad/s, 0 = off",
                  f32, 0, 1e5, reaching_bandwidth_rad_s,
                  "bound of the speed loop gain times the air-spring frequency"),
    SERVOPNEU_ROW(ProductSmcParams<Real>, 78, "product_smc.endgame.reading_offset", "counts", f32,
                  0, 0.999, endgame.reading_offset_counts,
                  "where the piston lies above the reading within its count: 0.5 for an encoder "
                  "that counts floor(x/count), 0 for a transducer that rounds"),
};

}  // namespace servopneu::fw::control
