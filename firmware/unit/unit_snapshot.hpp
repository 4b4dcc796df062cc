#pragma once
// Every signal of one tick, read-only, for the input registers, the trace row the host
// logs per tick and the page's live stream. Filled by PositioningUnit::tick()'s stages.
//
// The signals are also objects of the dictionary (kSignals below, input block `signals`
// 200-399): one name per signal in the registers, the trace columns and the page's
// columns, and the field carries the same name. A new signal is one field here and one
// row of kSignals (its offset after the last one); every consumer walks the list.
#include <cstddef>
#include <cstdint>
#include <limits>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"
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
  // Measurement (the sensor's position, as the twin's trace calls it) and estimate.
  Real x_meas_m = 0;
  Real y_est_m = 0;
  Real v_est_m_s = 0;
  Real a_est_m_s2 = 0;
  // Errors.
  Real e_m = 0;
  Real e_dot_m_s = 0;
  Real e_ddot_m_s2 = 0;
  // Valve: law output, what went to the DAC (after limits and safe state) and its code.
  Real u_law = 0;
  Real u = 0;
  std::uint16_t dac_code = 0;
  std::uint8_t onoff_mask = 0;  // the on/off valves' states (drivers/onoff_valves.hpp bits)
  // Chamber pressures (absolute) as the unit measures them, when the axis has sensors.
  bool has_pressures = false;
  Real pa_meas_pa = 0;
  Real pb_meas_pa = 0;
  // Drive state.
  DriveState state = DriveState::not_ready_to_switch_on;
  std::uint16_t statusword = 0;
  ErrorCode error_code = ErrorCode::none;
  std::int32_t position_nm = 0;
  std::int32_t velocity_um_s = 0;
  std::int32_t following_error_nm = 0;
  std::int32_t target_nm = 0;  // active set-point
  std::int16_t valve_mv = 0;   // around the closed centre
  // Force mode (mode -3): the piston force from the pressures, the ramped set value, the
  // press's status (ForceStatus) and its travel since the press began.
  Real force_n = 0;
  Real force_reference_n = 0;
  std::uint16_t force_status = 0;
  std::int32_t force_stroke_nm = 0;
  TickTiming timing{};  // input health block 100-113, not a signal of its own
};

// Where a signal is shown besides its input registers.
namespace signal_view {
inline constexpr std::uint8_t trace = 1u << 0;  // a column of the run's trace.csv
inline constexpr std::uint8_t web = 1u << 1;    // a column of the page's live stream
}  // namespace signal_view

template <typename Real>
struct SignalInfo {
  dictionary::ObjectInfo object;
  double (*get)(const UnitSnapshot<Real>&);
  std::uint8_t views;  // signal_view bits
};

namespace detail {
// A signal object: read-only, default 0, range the whole of its type.
constexpr dictionary::ObjectInfo signal_object(const dictionary::AddressBlock& block,
                                               std::uint16_t offset, const char* name,
                                               dictionary::ObjectType type, const char* unit,
                                               const char* doc) {
  using dictionary::ObjectType;
  double lo = 0;
  double hi = 0;
  switch (type) {
    case ObjectType::u16:
      hi = 65535;
      break;
    case ObjectType::i16:
      lo = -32768;
      hi = 32767;
      break;
    case ObjectType::u32:
      hi = 4294967295.0;
      break;
    case ObjectType::i32:
      lo = -2147483648.0;
      hi = 2147483647.0;
      break;
    case ObjectType::f32:
      lo = -static_cast<double>(std::numeric_limits<float>::max());
      hi = static_cast<double>(std::numeric_limits<float>::max());
      break;
  }
  return {dictionary::RegisterSpace::input,
          static_cast<std::uint16_t>(block.first + offset),
          name,
          type,
          unit,
          dictionary::Access::read_only,
          lo,
          hi,
          0.0,
          doc};
}
}  // namespace detail

// In the order of the trace's and the page's columns: the trace's unit columns are the
// `trace` rows in this order (between the twin's columns), so a row inserted among them
// reorders trace.csv; add new signals at the end. The signals the PLC interface fixed
// (statusword, position, ...) keep their addresses in the plc_status and health blocks;
// the others are in the signals block.
template <typename Real = float>
inline constexpr SignalInfo<Real> kSignals[] = {
    {detail::signal_object(dictionary::input::kPlcStatus, 12, "cycle", dictionary::ObjectType::u32,
                           "ticks", "control cycle counter, +1 per tick"),
     [](const UnitSnapshot<Real>& s) { return double(s.cycle); }, signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 0, "time_us", dictionary::ObjectType::u32,
                           "us",
                           "the tick's start time, Hal::micros() (the page shows it as time_s)"),
     [](const UnitSnapshot<Real>& s) { return double(s.time_us); }, 0},
    {detail::signal_object(dictionary::input::kSignals, 2, "x_meas_m", dictionary::ObjectType::f32,
                           "m", "position as the sensor reads it (offset applied)"),
     [](const UnitSnapshot<Real>& s) { return double(s.x_meas_m); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 4, "y_d_m", dictionary::ObjectType::f32,
                           "m", "demand position"),
     [](const UnitSnapshot<Real>& s) { return double(s.y_d_m); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 6, "y_d_dot_m_s",
                           dictionary::ObjectType::f32, "m/s", "demand velocity"),
     [](const UnitSnapshot<Real>& s) { return double(s.y_d_dot_m_s); }, signal_view::trace},
    {detail::signal_object(dictionary::input::kSignals, 8, "y_est_m", dictionary::ObjectType::f32,
                           "m", "estimated position (what the law sees)"),
     [](const UnitSnapshot<Real>& s) { return double(s.y_est_m); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 10, "v_est_m_s",
                           dictionary::ObjectType::f32, "m/s", "estimated velocity"),
     [](const UnitSnapshot<Real>& s) { return double(s.v_est_m_s); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 12, "a_est_m_s2",
                           dictionary::ObjectType::f32, "m/s^2", "estimated acceleration"),
     [](const UnitSnapshot<Real>& s) { return double(s.a_est_m_s2); }, signal_view::trace},
    {detail::signal_object(dictionary::input::kSignals, 14, "e_m", dictionary::ObjectType::f32, "m",
                           "position error y_d - y_est"),
     [](const UnitSnapshot<Real>& s) { return double(s.e_m); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 16, "e_dot_m_s",
                           dictionary::ObjectType::f32, "m/s", "velocity error"),
     [](const UnitSnapshot<Real>& s) { return double(s.e_dot_m_s); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 18, "e_ddot_m_s2",
                           dictionary::ObjectType::f32, "m/s^2", "acceleration error"),
     [](const UnitSnapshot<Real>& s) { return double(s.e_ddot_m_s2); }, signal_view::trace},
    {detail::signal_object(dictionary::input::kSignals, 20, "u_law", dictionary::ObjectType::f32,
                           "1", "the law's output, before limits and safe state"),
     [](const UnitSnapshot<Real>& s) { return double(s.u_law); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 22, "u", dictionary::ObjectType::f32, "1",
                           "valve command sent to the DAC (-1..1)"),
     [](const UnitSnapshot<Real>& s) { return double(s.u); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kPlcStatus, 0, "statusword",
                           dictionary::ObjectType::u16, "",
                           "0x6041 statusword (bits: docs/plc.md \"Statusword\")"),
     [](const UnitSnapshot<Real>& s) { return double(s.statusword); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kPlcStatus, 8, "error_code",
                           dictionary::ObjectType::u16, "",
                           "0x603F error code of the latched fault, 0 = none"),
     [](const UnitSnapshot<Real>& s) { return double(static_cast<std::uint16_t>(s.error_code)); },
     signal_view::trace | signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 24, "y_d_ddot_m_s2",
                           dictionary::ObjectType::f32, "m/s^2", "demand acceleration"),
     [](const UnitSnapshot<Real>& s) { return double(s.y_d_ddot_m_s2); }, 0},
    {detail::signal_object(dictionary::input::kSignals, 26, "dac_code", dictionary::ObjectType::u16,
                           "", "the valve DAC's code"),
     [](const UnitSnapshot<Real>& s) { return double(s.dac_code); }, 0},
    {detail::signal_object(dictionary::input::kSignals, 27, "has_pressures",
                           dictionary::ObjectType::u16, "",
                           "1 when the axis has valid chamber pressure readings"),
     [](const UnitSnapshot<Real>& s) { return s.has_pressures ? 1.0 : 0.0; }, 0},
    {detail::signal_object(dictionary::input::kSignals, 28, "pa_meas_pa",
                           dictionary::ObjectType::f32, "Pa",
                           "chamber A pressure (absolute) as measured; -1 without sensors"),
     [](const UnitSnapshot<Real>& s) { return s.has_pressures ? double(s.pa_meas_pa) : -1.0; },
     signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 30, "pb_meas_pa",
                           dictionary::ObjectType::f32, "Pa",
                           "chamber B pressure (absolute) as measured; -1 without sensors"),
     [](const UnitSnapshot<Real>& s) { return s.has_pressures ? double(s.pb_meas_pa) : -1.0; },
     signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 32, "state", dictionary::ObjectType::u16,
                           "", "CiA 402 drive state: 0 Not ready to switch on .. 7 Fault"),
     [](const UnitSnapshot<Real>& s) { return double(static_cast<int>(s.state)); },
     signal_view::web},
    {detail::signal_object(dictionary::input::kPlcStatus, 2, "position_nm",
                           dictionary::ObjectType::i32, "nm",
                           "0x6064 position actual value (the estimate)"),
     [](const UnitSnapshot<Real>& s) { return double(s.position_nm); }, 0},
    {detail::signal_object(dictionary::input::kPlcStatus, 4, "velocity_um_s",
                           dictionary::ObjectType::i32, "um/s",
                           "0x606C velocity actual value (the estimate)"),
     [](const UnitSnapshot<Real>& s) { return double(s.velocity_um_s); }, 0},
    {detail::signal_object(dictionary::input::kPlcStatus, 6, "following_error_nm",
                           dictionary::ObjectType::i32, "nm",
                           "0x60F4 following error actual value"),
     [](const UnitSnapshot<Real>& s) { return double(s.following_error_nm); }, signal_view::web},
    {detail::signal_object(
         dictionary::input::kPlcStatus, 11, "valve_mv", dictionary::ObjectType::i16, "mV",
         "what the DAC puts out, around the valve's nominal closed centre, in every state"),
     [](const UnitSnapshot<Real>& s) { return double(s.valve_mv); }, 0},
    {detail::signal_object(dictionary::input::kHealth, 16, "target_nm", dictionary::ObjectType::i32,
                           "nm", "the active set-point"),
     [](const UnitSnapshot<Real>& s) { return double(s.target_nm); }, signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 33, "onoff_mask",
                           dictionary::ObjectType::u16, "",
                           "the on/off valves' states: bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R"),
     [](const UnitSnapshot<Real>& s) { return double(s.onoff_mask); }, 0},
    {detail::signal_object(dictionary::input::kSignals, 34, "force_n", dictionary::ObjectType::f32,
                           "N",
                           "force actual value: (p_A - p_atm) A_A - (p_B - p_atm) A_B with the "
                           "axis model's areas, 0 without pressure sensors"),
     [](const UnitSnapshot<Real>& s) { return double(s.force_n); }, signal_view::web},
    {detail::signal_object(dictionary::input::kSignals, 36, "force_reference_n",
                           dictionary::ObjectType::f32, "N",
                           "mode -3: the ramped force set value while pressing"),
     [](const UnitSnapshot<Real>& s) { return double(s.force_reference_n); }, signal_view::web},
    {detail::signal_object(
         dictionary::input::kSignals, 38, "force_status", dictionary::ObjectType::u16, "",
         "mode -3: 0 idle, 1 approaching, 2 ramping, 3 holding, 4 interrupted, "
         "5 stroke exceeded, 6 refused (no pressure sensors, or the force out of reach)"),
     [](const UnitSnapshot<Real>& s) { return double(s.force_status); }, 0},
    {detail::signal_object(dictionary::input::kSignals, 39, "force_stroke_nm",
                           dictionary::ObjectType::i32, "nm",
                           "mode -3: the piston's travel since the press began"),
     [](const UnitSnapshot<Real>& s) { return double(s.force_stroke_nm); }, 0},
};

template <typename Real = float>
inline constexpr std::size_t kSignalCount = sizeof kSignals<Real> / sizeof kSignals<Real>[0];

}  // namespace servopneu::fw::unit
