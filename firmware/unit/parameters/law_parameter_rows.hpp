#pragma once
// The parameter-table rows of every control law (firmware/control/law_bank.hpp), as a
// macro that expands to rows of the row macro P(NAME, UNIT_TEXT, TYPE, LO, HI, FIELD)
// (unit_parameters.hpp). Row ranges are wide type bounds only; the laws' own valid()
// checks are applied to the whole set by parameters_valid(), so the law developers' range
// rules are the ones that hold. smcN is LawParams::smc[N], the N-th sliding mode
// configuration (LawKind N, law_name() gives its figure).
#include "firmware/control/law_bank.hpp"

// Wide bound for a real-valued gain or threshold.
#define SERVOPNEU_WIDE 1e9

#define SERVOPNEU_PID_GAINS_ROWS(P, NAME, PATH)                          \
  P(NAME ".kp", "u/m", f32, 0, SERVOPNEU_WIDE, PATH.kp_per_m),           \
      P(NAME ".ki", "u/(m s)", f32, 0, SERVOPNEU_WIDE, PATH.ki_per_m_s), \
      P(NAME ".kd", "u s/m", f32, 0, SERVOPNEU_WIDE, PATH.kd_s_per_m)

#define SERVOPNEU_PID_SHARED_ROWS(P, NAME, PATH)                                             \
  P(NAME ".derivative_tau", "s", f32, 0, 1, PATH.derivative_tau_s),                          \
      P(NAME ".derivative_source", "0 measurement, 1 estimate", i32, 0, 1,                   \
        PATH.derivative_source),                                                             \
      P(NAME ".anti_windup", "0 clamping, 1 back-calculation", i32, 0, 1, PATH.anti_windup), \
      P(NAME ".back_calculation_gain", "1/s", f32, 0, SERVOPNEU_WIDE,                        \
        PATH.back_calculation_gain_per_s),                                                   \
      P(NAME ".integral_limit", "u", f32, 0, 1, PATH.integral_limit),                        \
      P(NAME ".u_min", "u", f32, -1, 1, PATH.u_min),                                         \
      P(NAME ".u_max", "u", f32, -1, 1, PATH.u_max),                                         \
      P(NAME ".kff_v", "u s/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, PATH.kff_v_s_per_m),   \
      P(NAME ".kff_a", "u s^2/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, PATH.kff_a_s2_per_m)

#define SERVOPNEU_PULSE_POINT_ROWS(P, NAME, PATH, K)                             \
  P(NAME ".pulse.abs_e" #K, "m", f32, 0, SERVOPNEU_WIDE, PATH.pulse.abs_e_m[K]), \
      P(NAME ".pulse.n" #K, "samples", i32, 0, 65535, PATH.pulse.n[K])

#define SERVOPNEU_SMC_ROWS(P, I)                                                                  \
  P("smc" #I ".surface.kind", "0 one line, 1 two lines", i32, 0, 1, law.smc[I].surface.kind),     \
      P("smc" #I ".surface.lambda", "s", f32, 0, SERVOPNEU_WIDE, law.smc[I].surface.lambda_s),    \
      P("smc" #I ".surface.lambda1_near", "s", f32, 0, SERVOPNEU_WIDE,                            \
        law.smc[I].surface.lambda1_near_s),                                                       \
      P("smc" #I ".surface.lambda2_far", "s", f32, 0, SERVOPNEU_WIDE,                             \
        law.smc[I].surface.lambda2_far_s),                                                        \
      P("smc" #I ".surface.e_k", "m", f32, 0, SERVOPNEU_WIDE, law.smc[I].surface.e_k_m),          \
      P("smc" #I ".reaching.kind", "0 switching, 1 BL, 2 modified BL, 3 double modified BL", i32, \
        0, 3, law.smc[I].reaching.kind),                                                          \
      P("smc" #I ".reaching.u_max", "u", f32, 0, 1, law.smc[I].reaching.u_max),                   \
      P("smc" #I ".reaching.s_k", "m", f32, 0, SERVOPNEU_WIDE, law.smc[I].reaching.s_k_m),        \
      P("smc" #I ".reaching.u0", "u", f32, 0, 1, law.smc[I].reaching.u0),                         \
      P("smc" #I ".reaching.s_k1", "m", f32, 0, SERVOPNEU_WIDE, law.smc[I].reaching.s_k1_m),      \
      P("smc" #I ".reaching.s_k2", "m", f32, 0, SERVOPNEU_WIDE, law.smc[I].reaching.s_k2_m),      \
      P("smc" #I ".reaching.delta", "-", f32, 0, 1, law.smc[I].reaching.delta),                   \
      P("smc" #I ".accel.enabled", "0/1", i32, 0, 1, law.smc[I].accel.enabled),                   \
      P("smc" #I ".accel.s_a", "m", f32, 0, SERVOPNEU_WIDE, law.smc[I].accel.s_a_m),              \
      P("smc" #I ".pulse.enabled", "0/1", i32, 0, 1, law.smc[I].pulse.enabled),                   \
      P("smc" #I ".pulse.points", "count", i32, 1, 8, law.smc[I].pulse.points),                   \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 0),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 1),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 2),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 3),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 4),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 5),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 6),                                     \
      SERVOPNEU_PULSE_POINT_ROWS(P, "smc" #I, law.smc[I], 7),                                     \
      P("smc" #I ".pulse.amplitude_kind", "0 same as command, 1 fixed", i32, 0, 1,                \
        law.smc[I].pulse.amplitude_kind),                                                         \
      P("smc" #I ".pulse.amplitude", "u", f32, 0, 1, law.smc[I].pulse.amplitude)

#define SERVOPNEU_FUZZY_SET_ROWS(P, K)                               \
  P("fuzzy_pd.center" #K, "-", f32, -1, 1, law.fuzzy_pd.centers[K]), \
      P("fuzzy_pd.output" #K, "u", f32, -1, 1, law.fuzzy_pd.outputs[K])

#define SERVOPNEU_FUZZY_RULE_ROWS(P, I)                                            \
  P("fuzzy_pd.rule" #I "0", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][0]),     \
      P("fuzzy_pd.rule" #I "1", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][1]), \
      P("fuzzy_pd.rule" #I "2", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][2]), \
      P("fuzzy_pd.rule" #I "3", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][3]), \
      P("fuzzy_pd.rule" #I "4", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][4]), \
      P("fuzzy_pd.rule" #I "5", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][5]), \
      P("fuzzy_pd.rule" #I "6", "label 0-6", i32, 0, 6, law.fuzzy_pd.rules[I][6])

// The product law (product_smc.hpp): its nominal axis model, schedule, end-game and gains.
#define SERVOPNEU_PRODUCT_SMC_ROWS(P)                                                              \
  P("product_smc.model.bore", "m", f32, 0, 1, law.product_smc.model.bore_m),                       \
      P("product_smc.model.rod", "m, 0 = rodless", f32, 0, 1, law.product_smc.model.rod_m),        \
      P("product_smc.model.stroke", "m", f32, 0, 10, law.product_smc.model.stroke_m),              \
      P("product_smc.model.dead_volume_a", "m^3", f32, 0, 1,                                       \
        law.product_smc.model.dead_volume_a_m3),                                                   \
      P("product_smc.model.dead_volume_b", "m^3", f32, 0, 1,                                       \
        law.product_smc.model.dead_volume_b_m3),                                                   \
      P("product_smc.model.moving_mass", "kg, with the payload", f32, 0, 1e4,                      \
        law.product_smc.model.moving_mass_kg),                                                     \
      P("product_smc.model.supply", "Pa absolute", f32, 0, 5e6, law.product_smc.model.supply_pa),  \
      P("product_smc.model.atmosphere", "Pa", f32, 0, 2e5, law.product_smc.model.atmospheric_pa),  \
      P("product_smc.model.valve_conductance", "m^3/(s Pa)", f32, 0, 1e-5,                         \
        law.product_smc.model.valve_conductance_m3_per_s_pa),                                      \
      P("product_smc.model.valve_critical_ratio", "-", f32, 0, 1,                                  \
        law.product_smc.model.valve_critical_ratio),                                               \
      P("product_smc.model.valve_overlap", "fraction of travel", f32, 0, 0.5,                      \
        law.product_smc.model.valve_overlap),                                                      \
      P("product_smc.model.polytropic_index", "-", f32, 1, 1.4,                                    \
        law.product_smc.model.polytropic_index),                                                   \
      P("product_smc.model.temperature", "K", f32, 200, 400, law.product_smc.model.temperature_k), \
      P("product_smc.schedule.enabled", "0/1", i32, 0, 1, law.product_smc.schedule.enabled),       \
      P("product_smc.schedule.bandwidth_ratio", "lambda/w_n", f32, 0, 10,                          \
        law.product_smc.schedule.bandwidth_ratio),                                                 \
      P("product_smc.schedule.lambda_min", "1/s", f32, 0, SERVOPNEU_WIDE,                          \
        law.product_smc.schedule.lambda_min_per_s),                                                \
      P("product_smc.schedule.lambda_max", "1/s", f32, 0, SERVOPNEU_WIDE,                          \
        law.product_smc.schedule.lambda_max_per_s),                                                \
      P("product_smc.schedule.damping_ratio", "-", f32, 0, 10,                                     \
        law.product_smc.schedule.damping_ratio),                                                   \
      P("product_smc.endgame.enabled", "0/1", i32, 0, 1, law.product_smc.endgame.enabled),         \
      P("product_smc.endgame.count", "m", f32, 0, 0.01, law.product_smc.endgame.count_m),          \
      P("product_smc.endgame.hold_enter", "counts", f32, 0, SERVOPNEU_WIDE,                        \
        law.product_smc.endgame.hold_enter_counts),                                                \
      P("product_smc.endgame.hold_exit", "counts", f32, 0, SERVOPNEU_WIDE,                         \
        law.product_smc.endgame.hold_exit_counts),                                                 \
      P("product_smc.endgame.accept", "counts", f32, 0, SERVOPNEU_WIDE,                            \
        law.product_smc.endgame.accept_counts),                                                    \
      P("product_smc.endgame.accept_time", "s", f32, 0, 100,                                       \
        law.product_smc.endgame.accept_time_s),                                                    \
      P("product_smc.endgame.rest_speed", "m/s", f32, 0, 10,                                       \
        law.product_smc.endgame.rest_speed_m_s),                                                   \
      P("product_smc.endgame.near_band", "m", f32, 0, 10, law.product_smc.endgame.near_band_m),    \
      P("product_smc.endgame.creep_rate", "u/s", f32, 0, 1e3,                                      \
        law.product_smc.endgame.creep_rate_per_s),                                                 \
      P("product_smc.endgame.creep_max", "u", f32, 0, 1, law.product_smc.endgame.creep_max),       \
      P("product_smc.feedforward", "0/1", i32, 0, 1, law.product_smc.feedforward),                 \
      P("product_smc.reaching_gain", "-", f32, 0, SERVOPNEU_WIDE, law.product_smc.reaching_gain),  \
      P("product_smc.approach_speed", "m/s", f32, 0, 100, law.product_smc.approach_speed_m_s),     \
      P("product_smc.filter_theta", "0..0.999", f32, 0, 0.999, law.product_smc.filter_theta),      \
      P("product_smc.overlap_scale", "-", f32, 0, 2, law.product_smc.overlap_scale),               \
      P("product_smc.overlap_band", "u", f32, 0, 1, law.product_smc.overlap_band),                 \
      P("product_smc.u_max", "u", f32, 0, 1, law.product_smc.u_max),                               \
      P("product_smc.model.friction", "N", f32, 0, 1e5, law.product_smc.model.friction_n),         \
      P("product_smc.friction_speed", "m/s", f32, 0, 10, law.product_smc.friction_speed_m_s),      \
      P("product_smc.endgame.stop_lead", "s", f32, 0, 1, law.product_smc.endgame.stop_lead_s)

#define SERVOPNEU_LAW_ROWS(P)                                                                     \
  P("law_kind", "LawKind 0-14 (docs/plc.md)", i32, 0, 14, law_kind), SERVOPNEU_SMC_ROWS(P, 0),    \
      SERVOPNEU_SMC_ROWS(P, 1), SERVOPNEU_SMC_ROWS(P, 2), SERVOPNEU_SMC_ROWS(P, 3),               \
      SERVOPNEU_SMC_ROWS(P, 4), SERVOPNEU_SMC_ROWS(P, 5), SERVOPNEU_SMC_ROWS(P, 6),               \
      SERVOPNEU_SMC_ROWS(P, 7), SERVOPNEU_PID_GAINS_ROWS(P, "pid", law.pid.gains),                \
      SERVOPNEU_PID_SHARED_ROWS(P, "pid", law.pid.shared),                                        \
      SERVOPNEU_PID_GAINS_ROWS(P, "nonlinear_pid.near", law.nonlinear_pid.near),                  \
      SERVOPNEU_PID_GAINS_ROWS(P, "nonlinear_pid.far", law.nonlinear_pid.far),                    \
      P("nonlinear_pid.e_scale", "m", f32, 0, SERVOPNEU_WIDE, law.nonlinear_pid.e_scale_m),       \
      P("nonlinear_pid.dead_zone", "u", f32, 0, 1, law.nonlinear_pid.dead_zone),                  \
      P("nonlinear_pid.dead_zone_band", "u", f32, 0, 1, law.nonlinear_pid.dead_zone_band),        \
      SERVOPNEU_PID_SHARED_ROWS(P, "nonlinear_pid", law.nonlinear_pid.shared),                    \
      P("pva.kp", "u/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.pva.kp_per_m),                 \
      P("pva.kv", "u s/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.pva.kv_s_per_m),             \
      P("pva.ka", "u s^2/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.pva.ka_s2_per_m),          \
      P("pva.kff_v", "u s/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.pva.kff_v_s_per_m),       \
      P("pva.kff_a", "u s^2/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.pva.kff_a_s2_per_m),    \
      P("pva.dead_zone", "u", f32, 0, 1, law.pva.dead_zone),                                      \
      P("pva.dead_zone_band", "u", f32, 0, 1, law.pva.dead_zone_band),                            \
      P("pva.u_limit", "u", f32, 0, 1, law.pva.u_limit),                                          \
      P("adaptive_str.prior_gain", "m/s", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE,                   \
        law.adaptive_str.prior_gain_m_s),                                                         \
      P("adaptive_str.prior_tau", "s", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.prior_tau_s),     \
      P("adaptive_str.prior_load", "u", f32, -1, 1, law.adaptive_str.prior_load_u),               \
      P("adaptive_str.gain_min", "m/s", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.gain_min_m_s),   \
      P("adaptive_str.gain_max", "m/s", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.gain_max_m_s),   \
      P("adaptive_str.tau_min", "s", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.tau_min_s),         \
      P("adaptive_str.tau_max", "s", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.tau_max_s),         \
      P("adaptive_str.load_max", "u", f32, 0, SERVOPNEU_WIDE, law.adaptive_str.load_max_u),       \
      P("adaptive_str.position_time_constant", "s", f32, 0, SERVOPNEU_WIDE,                       \
        law.adaptive_str.position_time_constant_s),                                               \
      P("adaptive_str.velocity_time_constant", "s", f32, 0, SERVOPNEU_WIDE,                       \
        law.adaptive_str.velocity_time_constant_s),                                               \
      P("adaptive_str.integral_time", "s", f32, 0, SERVOPNEU_WIDE,                                \
        law.adaptive_str.integral_time_s),                                                        \
      P("adaptive_str.integral_limit", "m/s", f32, 0, SERVOPNEU_WIDE,                             \
        law.adaptive_str.integral_limit_m_s),                                                     \
      P("adaptive_str.integral_band", "m", f32, 0, SERVOPNEU_WIDE,                                \
        law.adaptive_str.integral_band_m),                                                        \
      P("adaptive_str.forgetting", "-", f32, 0, 1, law.adaptive_str.forgetting),                  \
      P("adaptive_str.initial_covariance", "-", f32, 0, SERVOPNEU_WIDE,                           \
        law.adaptive_str.initial_covariance),                                                     \
      P("adaptive_str.covariance_trace_max", "-", f32, 0, SERVOPNEU_WIDE,                         \
        law.adaptive_str.covariance_trace_max),                                                   \
      P("adaptive_str.adaptation_dead_zone", "m/s", f32, 0, SERVOPNEU_WIDE,                       \
        law.adaptive_str.adaptation_dead_zone_m_s),                                               \
      P("adaptive_str.adapt", "0/1", i32, 0, 1, law.adaptive_str.adapt),                          \
      P("adaptive_str.u_limit", "u", f32, 0, 1, law.adaptive_str.u_limit),                        \
      P("fuzzy_pd.e_scale", "m", f32, 0, SERVOPNEU_WIDE, law.fuzzy_pd.e_scale_m),                 \
      P("fuzzy_pd.de_scale", "m/s", f32, 0, SERVOPNEU_WIDE, law.fuzzy_pd.de_scale_m_s),           \
      SERVOPNEU_FUZZY_SET_ROWS(P, 0), SERVOPNEU_FUZZY_SET_ROWS(P, 1),                             \
      SERVOPNEU_FUZZY_SET_ROWS(P, 2), SERVOPNEU_FUZZY_SET_ROWS(P, 3),                             \
      SERVOPNEU_FUZZY_SET_ROWS(P, 4), SERVOPNEU_FUZZY_SET_ROWS(P, 5),                             \
      SERVOPNEU_FUZZY_SET_ROWS(P, 6), SERVOPNEU_FUZZY_RULE_ROWS(P, 0),                            \
      SERVOPNEU_FUZZY_RULE_ROWS(P, 1), SERVOPNEU_FUZZY_RULE_ROWS(P, 2),                           \
      SERVOPNEU_FUZZY_RULE_ROWS(P, 3), SERVOPNEU_FUZZY_RULE_ROWS(P, 4),                           \
      SERVOPNEU_FUZZY_RULE_ROWS(P, 5), SERVOPNEU_FUZZY_RULE_ROWS(P, 6),                           \
      P("fuzzy_pd.u_scale", "-", f32, 0, SERVOPNEU_WIDE, law.fuzzy_pd.u_scale),                   \
      P("fuzzy_pd.ki", "u/(m s)", f32, 0, SERVOPNEU_WIDE, law.fuzzy_pd.ki_per_m_s),               \
      P("fuzzy_pd.integral_limit", "u", f32, 0, 1, law.fuzzy_pd.integral_limit),                  \
      P("neural_rbf.lambda", "1/s", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.lambda_per_s),         \
      P("neural_rbf.k_s", "u s/m", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.k_s_s_per_m),           \
      P("neural_rbf.kff_v", "u s/m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE,                        \
        law.neural_rbf.kff_v_s_per_m),                                                            \
      P("neural_rbf.v_max", "m/s", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.v_max_m_s),             \
      P("neural_rbf.y_min", "m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.neural_rbf.y_min_m),   \
      P("neural_rbf.y_max", "m", f32, -SERVOPNEU_WIDE, SERVOPNEU_WIDE, law.neural_rbf.y_max_m),   \
      P("neural_rbf.learning_rate", "-", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.learning_rate),   \
      P("neural_rbf.e_modification", "-", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.e_modification), \
      P("neural_rbf.learning_dead_zone", "m/s", f32, 0, SERVOPNEU_WIDE,                           \
        law.neural_rbf.learning_dead_zone_m_s),                                                   \
      P("neural_rbf.weight_max", "u", f32, 0, SERVOPNEU_WIDE, law.neural_rbf.weight_max),         \
      P("neural_rbf.learn", "0/1", i32, 0, 1, law.neural_rbf.learn), SERVOPNEU_PRODUCT_SMC_ROWS(P)
