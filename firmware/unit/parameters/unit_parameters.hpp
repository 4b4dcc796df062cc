#pragma once
// Everything the PLC or the host may configure while the unit is not enabled, and the
// table that maps it to holding registers 110 + 2k (docs/plc.md). The order of the table
// is the register layout: append, never reorder, and bump kParameterLayoutVersion when a
// row changes meaning (the persistence blob carries it).
#include <cstdint>

#include "firmware/control/law_bank.hpp"
#include "firmware/drivers/ssi_reader.hpp"
#include "firmware/drivers/valve_dac.hpp"
#include "firmware/estimation/estimator.hpp"
#include "firmware/motion/demand_generator.hpp"
#include "firmware/unit/parameters/law_parameter_rows.hpp"
#include "firmware/unit/parameters/parameter_table.hpp"
#include "firmware/unit/unit_config.hpp"

namespace servopneu::fw::unit {

// Bumped whenever rows are added, removed or reordered: a stored blob of another layout is
// refused as bad_version (the unit keeps its defaults and says why). 2: product_smc rows and
// the safe-state ranges of valve_null and safe_valve_command.
inline constexpr std::uint16_t kParameterLayoutVersion = 2;

// The rows that define the safe state are bounded so that no value a client may write
// makes it unsafe (docs/plc.md "Who may write what"): the valve's null is a calibration
// within 0.25 V of the nominal 5 V closed centre (a proportional valve's tolerance is
// about 0.1 V), and the safe command may bias the spool by 1/16 of its travel at most
// (a slow drift, never a drive into an end stop). Both bounds are exact in float32.
inline constexpr double kValveNullMinV = 4.75;
inline constexpr double kValveNullMaxV = 5.25;
inline constexpr double kSafeValveCommandMax = 0.0625;

template <typename Real = float>
struct UnitParameters {
  UnitConfig<Real> unit{};
  estimation::EstimatorConfig<Real> estimator{};
  // Kind, jerk bound and sine of the demand; v and a come per move from the PLC profile
  // objects (0 = unit.max_velocity / max_acceleration).
  motion::DemandConfig<Real> motion{};
  drivers::ValveDacConfig<Real> valve{};
  drivers::SsiConfig ssi{};
  // The control law: which one runs, and every law's parameters (LawBank).
  control::LawKind law_kind = control::LawKind::smc_fig17_18;
  control::LawParams<Real> law{};
};

template <typename Real>
inline constexpr ParamDescriptor<UnitParameters<Real>> kParameterTable[] = {
#define P(NAME, UNIT_TEXT, TYPE, LO, HI, FIELD) \
  SERVOPNEU_PARAM(UnitParameters<Real>, NAME, UNIT_TEXT, TYPE, LO, HI, FIELD)
    // the unit
    P("sensor_kind", "0 incr, 1 ssi, 2 fine", i32, 0, 2, unit.sensor),
    P("position_offset", "nm", i32, -2e9, 2e9, unit.position_offset_nm),
    P("soft_limit_min", "nm", i32, -2e9, 2e9, unit.soft_limit_min_nm),
    P("soft_limit_max", "nm", i32, -2e9, 2e9, unit.soft_limit_max_nm),
    P("max_velocity", "um/s", i32, 1, 5e6, unit.max_velocity_um_s),
    P("max_acceleration", "um/s^2", i32, 1, 1e9, unit.max_acceleration_um_s2),
    P("quick_stop_deceleration", "um/s^2", i32, 1, 1e9, unit.quick_stop_deceleration_um_s2),
    P("valve_limit", "1 = full spool", f32, 0.01, 1, unit.valve_limit),
    P("safe_valve_command", "0 = closed centre", f32, -kSafeValveCommandMax, kSafeValveCommandMax,
      unit.safe_valve_command),
    P("quick_stop_option", "2 or 6 (0x605A)", i32, 2, 6, unit.quick_stop_option),
    P("illegal_transitions_max", "count", i32, 0, 1e6, unit.illegal_transitions_max),
    P("ssi_bad_frames_max", "consecutive frames", i32, 0, 1000, unit.ssi_bad_frames_max),
    P("frozen_time", "ms, 0 = off", i32, 0, 60000, unit.frozen_time_ms),
    P("frozen_valve_threshold", "|u|", f32, 0.05, 1, unit.frozen_valve_threshold),
    P("supply_min_pressure", "Pa absolute", i32, 0, 1e6, unit.supply_min_pa),
    P("supply_low_time", "ms, 0 = off", i32, 0, 60000, unit.supply_low_time_ms),
    P("cycle_time", "us, the host's tick only", i32, 100, 100000, unit.cycle_us),
    P("deadline_tolerance", "us", i32, 0, 100000, unit.deadline_tolerance_us),
    // the estimator (firmware/estimation/)
    P("estimator_kind", "0 bd, 1 levant, 2 abg, 3 kalman", i32, 0, 3, estimator.kind),
    P("levant_lipschitz", "m/s^3", f32, 1e-3, 1e7, estimator.levant.lipschitz_m_s3),
    P("levant_lambda0", "-", f32, 0.01, 100, estimator.levant.lambda0),
    P("levant_lambda1", "-", f32, 0.01, 100, estimator.levant.lambda1),
    P("levant_lambda2", "-", f32, 0.01, 100, estimator.levant.lambda2),
    P("abg_theta", "0..0.999", f32, 0, 0.999, estimator.alpha_beta_gamma.theta),
    P("kalman_jerk_psd", "m^2/s^5", f32, 1e-6, 1e9, estimator.kalman.jerk_psd_m2_s5),
    P("kalman_quantum", "m", f32, 1e-10, 1e-2, estimator.kalman.quantum_m),
    P("kalman_initial_v_std", "m/s", f32, 1e-6, 100, estimator.kalman.initial_v_std_m_s),
    P("kalman_initial_a_std", "m/s^2", f32, 1e-6, 1e4, estimator.kalman.initial_a_std_m_s2),
    // the demand generator (firmware/motion/)
    P("demand_kind", "0 step, 1 trapezoid, 2 scurve, 3 sine", i32, 0, 3, motion.kind),
    P("demand_jerk_max", "m/s^3", f32, 1e-3, 1e6, motion.limits.j_max_m_s3),
    P("sine_amplitude", "m", f32, 0, 1, motion.sine.amplitude_m),
    P("sine_frequency", "Hz", f32, 1e-3, 100, motion.sine.frequency_hz),
    // valve DAC calibration and SSI plausibility (firmware/drivers/)
    P("valve_null", "V", f32, kValveNullMinV, kValveNullMaxV, valve.null_v),
    P("valve_gain", "-", f32, 0.1, 2, valve.gain),
    P("ssi_min_count", "count", i32, 0, 16777215, ssi.min_count),
    P("ssi_max_count", "count", i32, 0, 16777215, ssi.max_count),
    P("ssi_max_jump", "count/tick", i32, 1, 16777215, ssi.max_jump_counts_per_tick),
    // the control laws (firmware/control/)
    SERVOPNEU_LAW_ROWS(P),
#undef P
};

template <typename Real>
inline constexpr std::size_t kParameterCount = sizeof(kParameterTable<Real>) /
                                               sizeof(kParameterTable<Real>[0]);

// Range of every row plus the rules that span rows.
template <typename Real>
bool parameters_valid(const UnitParameters<Real>& p) {
  if (!all_in_range(kParameterTable<Real>, p)) return false;
  const auto qs = p.unit.quick_stop_option;
  if (qs != QuickStopOption::ramp_then_switch_on_disabled &&
      qs != QuickStopOption::ramp_then_stay) {
    return false;
  }
  // The laws' own rules (firmware/control/), for every law, selected or not.
  return p.unit.soft_limit_min_nm < p.unit.soft_limit_max_nm && p.ssi.min_count < p.ssi.max_count &&
         control::valid(p.law);
}

}  // namespace servopneu::fw::unit
