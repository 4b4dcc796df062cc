#pragma once
// The smc block's parameter objects (holding 1600-): the sliding mode configuration
// selector and the parameters of the one sliding mode controller (LawParams::smc).
// Each row's offset is permanent (the object's address is its block's base + offset,
// firmware/dictionary/address_blocks.hpp): append new rows at the end, never renumber.
#include "firmware/control/law_bank.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::control {

template <typename Real>
inline constexpr dictionary::Row<LawParams<Real>> kSmcRows[] = {
    dictionary::Row<LawParams<Real>>{
        0, "smc.configuration",
        "0 classical, 1 fig6_7, 2 fig9_10, 3 fig11, 4 fig12, 5 fig13, 6 fig14_15, 7 fig17_18",
        dictionary::ParamType::i32, 0, kSmcConfigCount - 1,
        "sliding mode configuration; writing it writes its preset into smc.*, then the "
        "smc.* values of the same write",
        [](const LawParams<Real>& p) { return dictionary::detail::to_double(p.smc_configuration); },
        [](LawParams<Real>& p, double v) {
          dictionary::detail::from_double(p.smc_configuration, v);
        },
        [](LawParams<Real>& p, double v) {
          p.smc = smc_preset<Real>(static_cast<SmcConfig>(static_cast<int>(v)));
        }},
    SERVOPNEU_ROW(LawParams<Real>, 2, "smc.surface.kind", "0 one line, 1 two lines", i32, 0, 1,
                  smc.surface.kind, "sliding surface: one line or two lines"),
    SERVOPNEU_ROW(LawParams<Real>, 4, "smc.surface.lambda", "s", f32, 0, dictionary::kWide,
                  smc.surface.lambda_s, "slope of the one-line surface"),
    SERVOPNEU_ROW(LawParams<Real>, 6, "smc.surface.lambda1_near", "s", f32, 0, dictionary::kWide,
                  smc.surface.lambda1_near_s, "two-line surface: slope near the target"),
    SERVOPNEU_ROW(LawParams<Real>, 8, "smc.surface.lambda2_far", "s", f32, 0, dictionary::kWide,
                  smc.surface.lambda2_far_s, "two-line surface: slope far from the target"),
    SERVOPNEU_ROW(LawParams<Real>, 10, "smc.surface.e_k", "m", f32, 0, dictionary::kWide,
                  smc.surface.e_k_m, "two-line surface: error where the two lines meet"),
    SERVOPNEU_ROW(LawParams<Real>, 12, "smc.reaching.kind",
                  "0 switching, 1 BL, 2 modified BL, 3 double modified BL", i32, 0, 3,
                  smc.reaching.kind, "reaching law"),
    SERVOPNEU_ROW(LawParams<Real>, 14, "smc.reaching.u_max", "u", f32, 0, 1, smc.reaching.u_max,
                  "reaching law: largest command"),
    SERVOPNEU_ROW(LawParams<Real>, 16, "smc.reaching.s_k", "m", f32, 0, dictionary::kWide,
                  smc.reaching.s_k_m, "boundary layer: width"),
    SERVOPNEU_ROW(LawParams<Real>, 18, "smc.reaching.u0", "u", f32, 0, 1, smc.reaching.u0,
                  "modified boundary layer: command at the surface"),
    SERVOPNEU_ROW(LawParams<Real>, 20, "smc.reaching.s_k1", "m", f32, 0, dictionary::kWide,
                  smc.reaching.s_k1_m, "double modified boundary layer: inner width"),
    SERVOPNEU_ROW(LawParams<Real>, 22, "smc.reaching.s_k2", "m", f32, 0, dictionary::kWide,
                  smc.reaching.s_k2_m, "double modified boundary layer: outer width"),
    SERVOPNEU_ROW(LawParams<Real>, 24, "smc.reaching.delta", "-", f32, 0, 1, smc.reaching.delta,
                  "double modified boundary layer: step between the layers"),
    SERVOPNEU_ROW(LawParams<Real>, 26, "smc.accel.enabled", "0/1", i32, 0, 1, smc.accel.enabled,
                  "acceleration correction on"),
    SERVOPNEU_ROW(LawParams<Real>, 28, "smc.accel.s_a", "m", f32, 0, dictionary::kWide,
                  smc.accel.s_a_m, "acceleration correction: surface value it acts within"),
    SERVOPNEU_ROW(LawParams<Real>, 30, "smc.pulse.enabled", "0/1", i32, 0, 1, smc.pulse.enabled,
                  "pulse-number modification on"),
    SERVOPNEU_ROW(LawParams<Real>, 32, "smc.pulse.points", "count", i32, 1, 8, smc.pulse.points,
                  "pulse-number modification: points of the |e| -> n table in use"),
    SERVOPNEU_ROW(LawParams<Real>, 34, "smc.pulse.abs_e0", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[0], "pulse-number table: |e| of point 0"),
    SERVOPNEU_ROW(LawParams<Real>, 36, "smc.pulse.n0", "samples", i32, 0, 65535, smc.pulse.n[0],
                  "pulse-number table: pulse period of point 0"),
    SERVOPNEU_ROW(LawParams<Real>, 38, "smc.pulse.abs_e1", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[1], "pulse-number table: |e| of point 1"),
    SERVOPNEU_ROW(LawParams<Real>, 40, "smc.pulse.n1", "samples", i32, 0, 65535, smc.pulse.n[1],
                  "pulse-number table: pulse period of point 1"),
    SERVOPNEU_ROW(LawParams<Real>, 42, "smc.pulse.abs_e2", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[2], "pulse-number table: |e| of point 2"),
    SERVOPNEU_ROW(LawParams<Real>, 44, "smc.pulse.n2", "samples", i32, 0, 65535, smc.pulse.n[2],
                  "pulse-number table: pulse period of point 2"),
    SERVOPNEU_ROW(LawParams<Real>, 46, "smc.pulse.abs_e3", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[3], "pulse-number table: |e| of point 3"),
    SERVOPNEU_ROW(LawParams<Real>, 48, "smc.pulse.n3", "samples", i32, 0, 65535, smc.pulse.n[3],
                  "pulse-number table: pulse period of point 3"),
    SERVOPNEU_ROW(LawParams<Real>, 50, "smc.pulse.abs_e4", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[4], "pulse-number table: |e| of point 4"),
    SERVOPNEU_ROW(LawParams<Real>, 52, "smc.pulse.n4", "samples", i32, 0, 65535, smc.pulse.n[4],
                  "pulse-number table: pulse period of point 4"),
    SERVOPNEU_ROW(LawParams<Real>, 54, "smc.pulse.abs_e5", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[5], "pulse-number table: |e| of point 5"),
    SERVOPNEU_ROW(LawParams<Real>, 56, "smc.pulse.n5", "samples", i32, 0, 65535, smc.pulse.n[5],
                  "pulse-number table: pulse period of point 5"),
    SERVOPNEU_ROW(LawParams<Real>, 58, "smc.pulse.abs_e6", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[6], "pulse-number table: |e| of point 6"),
    SERVOPNEU_ROW(LawParams<Real>, 60, "smc.pulse.n6", "samples", i32, 0, 65535, smc.pulse.n[6],
                  "pulse-number table: pulse period of point 6"),
    SERVOPNEU_ROW(LawParams<Real>, 62, "smc.pulse.abs_e7", "m", f32, 0, dictionary::kWide,
                  smc.pulse.abs_e_m[7], "pulse-number table: |e| of point 7"),
    SERVOPNEU_ROW(LawParams<Real>, 64, "smc.pulse.n7", "samples", i32, 0, 65535, smc.pulse.n[7],
                  "pulse-number table: pulse period of point 7"),
    SERVOPNEU_ROW(LawParams<Real>, 66, "smc.pulse.amplitude_kind", "0 same as command, 1 fixed",
                  i32, 0, 1, smc.pulse.amplitude_kind,
                  "pulse amplitude: the command's, or a fixed one"),
    SERVOPNEU_ROW(LawParams<Real>, 68, "smc.pulse.amplitude", "u", f32, 0, 1, smc.pulse.amplitude,
                  "fixed pulse amplitude"),
    SERVOPNEU_ROW(LawParams<Real>, 70, "smc.accel.variant", "0 literal, 1 release at rest", i32, 0,
                  1, smc.accel.variant,
                  "acceleration correction variant: the thesis's table, or its u = 0 regions "
                  "only while the piston moves"),
    SERVOPNEU_ROW(LawParams<Real>, 72, "smc.accel.rest_speed", "m/s", f32, 0, 1,
                  smc.accel.rest_speed_m_s,
                  "acceleration correction, release at rest: speed below which the piston is "
                  "at rest"),
    SERVOPNEU_ROW(LawParams<Real>, 74, "smc.pulse.region", "0 outside the layer, 1 |s| >= s_p", i32,
                  0, 1, smc.pulse.region,
                  "pulse-number modification region: outside the boundary layer (thesis), or "
                  "where |s| >= s_p"),
    SERVOPNEU_ROW(LawParams<Real>, 76, "smc.pulse.s_p", "m", f32, 0, dictionary::kWide,
                  smc.pulse.s_p_m, "pulse-number modification: |s| from which it acts"),
};

}  // namespace servopneu::fw::control
