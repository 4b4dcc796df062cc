#pragma once
// Every signal of one tick, read-only, for the trace row the host logs per tick and for
// the input registers. Filled at the end of PositioningUnit::tick().
#include <cstdint>

#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/supervision/error_code.hpp"
#include "firmware/unit/supervision/tick_timing.hpp"

namespace servopneu::fw::unit {

template <typename Real = float>
struct UnitSnapshot {
  std::uint32_t cycle = 0;  // control cycle counter, +1 per tick
  std::uint32_t time_us = 0;
  // Demand and its derivatives.
  Real y_d_m = 0;
  Real y_d_dot_m_s = 0;
  Real y_d_ddot_m_s2 = 0;
  // Measurement and estimate.
  Real y_meas_m = 0;
  Real y_m = 0;
  Real v_m_s = 0;
  Real a_m_s2 = 0;
  // Errors.
  Real e_m = 0;
  Real e_dot_m_s = 0;
  Real e_ddot_m_s2 = 0;
  // Valve: law output, what went to the DAC (after limits and safe state) and its code.
  Real u_law = 0;
  Real u = 0;
  std::uint16_t dac_code = 0;
  // Chamber pressures (absolute), when the axis has sensors.
  bool has_pressures = false;
  Real pa_pa = 0;
  Real pb_pa = 0;
  // Drive state.
  DriveState state = DriveState::not_ready_to_switch_on;
  std::uint16_t statusword = 0;
  ErrorCode error_code = ErrorCode::none;
  std::int32_t position_nm = 0;
  std::int32_t velocity_um_s = 0;
  std::int32_t following_error_nm = 0;
  std::int32_t target_nm = 0;  // active set-point
  std::int16_t valve_mv = 0;   // around the closed centre
  TickTiming timing{};
};

}  // namespace servopneu::fw::unit
