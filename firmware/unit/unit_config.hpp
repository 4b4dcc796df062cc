#pragma once
// The unit's own settings (everything that is not a control-law, estimator or demand
// parameter): sensor, limits, monitors, safe state. Integer units where the PLC map uses
// integers (nm, um/s, ms), so a value read back is bit-exact what was written.
#include <cstdint>

#include "firmware/hal.hpp"

namespace servopneu::fw::unit {

// CiA 402 quick stop option code 0x605A, the two behaviours this unit offers.
enum class QuickStopOption : std::uint8_t {
  ramp_then_switch_on_disabled = 2,
  ramp_then_stay = 6,  // stays in Quick stop active, transition 16 back to enabled
};

template <typename Real = float>
struct UnitConfig {
  PositionSensorKind sensor = PositionSensorKind::incremental;
  // position = sensor reading + offset; the default frame has 0 at the retracted end.
  std::int32_t position_offset_nm = 0;
  // Software limits (0x607D). Default: the reference cylinder's 200 mm stroke
  // (docs/twin.md, DSNU-25-200) minus 5 mm at each end stop.
  std::int32_t soft_limit_min_nm = 5'000'000;
  std::int32_t soft_limit_max_nm = 195'000'000;
  // What a profile value of 0 means, and the quick-stop ramp (0x6085). The maxima are
  // motion::MotionLimits' defaults (0.3 m/s, 3 m/s^2, within what a DSNU-25 reaches).
  std::uint32_t max_velocity_um_s = 300'000;
  std::uint32_t max_acceleration_um_s2 = 3'000'000;
  std::uint32_t quick_stop_deceleration_um_s2 = 10'000'000;
  // Valve: command limit and the safe command of the fault reaction (0 = closed centre).
  Real valve_limit = Real(1);
  Real safe_valve_command = Real(0);
  QuickStopOption quick_stop_option = QuickStopOption::ramp_then_switch_on_disabled;
  // Position sensor monitor (fault 0x7305).
  std::uint32_t illegal_transitions_max = 0;  // more new illegal A/B edges than this: fault
  std::uint16_t ssi_bad_frames_max = 2;       // consecutive bad SSI frames tolerated
  std::uint16_t frozen_time_ms = 300;         // 0 = off
  Real frozen_valve_threshold = Real(0.5);    // |u| at or above this counts as "driving hard"
  // Supply pressure monitor (fault 0x3120), only with pressure sensors: the higher chamber
  // pressure stays below this for the time while the unit drives the valve.
  std::uint32_t supply_min_pa = 200'000;   // absolute
  std::uint16_t supply_low_time_ms = 500;  // 0 = off
  // Timing: nominal control period and the lateness that counts as a missed deadline.
  std::uint32_t cycle_us = 2000;
  std::uint32_t deadline_tolerance_us = 500;
  // Target reached (statusword bit 10) also needs the position law's hold on the target, for
  // a law that has one (product_smc's end-game): the window alone rose on a reading one
  // count off that the law was still working on (within the one-count window, but the
  // piston one to two counts off), and fell with the lurch that followed (docs/plc.md,
  // "What a PLC can expect"). Laws without a hold, and windows wider than two of the law's
  // counts (a finer sensor): the window alone. 0: the window alone.
  bool target_reached_on_hold = true;
};

}  // namespace servopneu::fw::unit
