#pragma once
// The neural_rbf block's parameter objects (holding 2400-): the fields of RbfParams.
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/rbf_compensator.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<RbfParams<Real>> kRbfRows[] = {
    SERVOPNEU_ROW(RbfParams<Real>, 0, "neural_rbf.lambda", "1/s", f32, 0, dictionary::kWide,
                  lambda_per_s, "slope of the sliding variable"),
    SERVOPNEU_ROW(RbfParams<Real>, 2, "neural_rbf.k_s", "u s/m", f32, 0, dictionary::kWide,
                  k_s_s_per_m, "gain on the sliding variable"),
    SERVOPNEU_ROW(RbfParams<Real>, 4, "neural_rbf.kff_v", "u s/m", f32, -dictionary::kWide,
                  dictionary::kWide, kff_v_s_per_m, "velocity feedforward gain"),
    SERVOPNEU_ROW(RbfParams<Real>, 6, "neural_rbf.v_max", "m/s", f32, 0, dictionary::kWide,
                  v_max_m_s, "velocity at the edge of the network's input range"),
    SERVOPNEU_ROW(RbfParams<Real>, 8, "neural_rbf.y_min", "m", f32, -dictionary::kWide,
                  dictionary::kWide, y_min_m, "lowest position of the network's input range"),
    SERVOPNEU_ROW(RbfParams<Real>, 10, "neural_rbf.y_max", "m", f32, -dictionary::kWide,
                  dictionary::kWide, y_max_m, "highest position of the network's input range"),
    SERVOPNEU_ROW(RbfParams<Real>, 12, "neural_rbf.learning_rate", "-", f32, 0, dictionary::kWide,
                  learning_rate, "learning rate of the weights"),
    SERVOPNEU_ROW(RbfParams<Real>, 14, "neural_rbf.e_modification", "-", f32, 0, dictionary::kWide,
                  e_modification, "e-modification gain (keeps the weights bounded)"),
    SERVOPNEU_ROW(RbfParams<Real>, 16, "neural_rbf.learning_dead_zone", "m/s", f32, 0,
                  dictionary::kWide, learning_dead_zone_m_s,
                  "sliding variable below which the weights do not learn"),
    SERVOPNEU_ROW(RbfParams<Real>, 18, "neural_rbf.weight_max", "u", f32, 0, dictionary::kWide,
                  weight_max, "bound of each weight"),
    SERVOPNEU_ROW(RbfParams<Real>, 20, "neural_rbf.learn", "0/1", i32, 0, 1, learn, "learning on"),
};

}  // namespace servopneu::fw::control
