#pragma once
// Force mode (mode of operation -3, docs/plc.md "Force mode"): the force set value, its
// ramp, the force window that counts as reached, the permitted stroke and the force
// loop's gains, one parameter set like every other (holding 3600-, the force block:
// readable, writable outside Operation enabled, saved and restored with holding 100).
// Each row's offset is permanent: append new rows at the end, never renumber.
#include <cstdint>

#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::unit {

struct ForceParams {
  // The force to hold, N: F = (p_A - p_atm) A_A - (p_B - p_atm) A_B from the chamber
  // pressures and the axis model's areas; + pushes towards larger positions.
  float target_n = 100.0f;
  // How fast the force set value moves from the force at the press's start to the target:
  // a workpiece is loaded gradually, not with the valve's full force rate.
  float ramp_n_s = 500.0f;
  // |F - target| within this for window_time (after the ramp) is "force reached" (bit 10).
  float window_n = 5.0f;
  std::int32_t window_time_ms = 50;
  // The farthest the piston may travel from where the press began: beyond it the workpiece
  // is missing (or gave way), and the unit stops and faults with 0xFF20.
  std::int32_t stroke_nm = 10'000'000;
  // The pressure-difference loop: its bandwidth (the command is scaled by the valve's
  // force rate per command, so this is the loop's speed whatever the axis), the integral
  // time that removes the offset of the spool's leakage and the friction (0 = off) and a
  // low-pass of the measured force against the pressure sensors' noise.
  float bandwidth_rad_s = 40.0f;
  float integral_time_ms = 60.0f;
  float filter_ms = 4.0f;
};

constexpr bool valid(const ForceParams& p) {
  return p.ramp_n_s > 0 && p.window_n >= 0 && p.stroke_nm > 0 && p.bandwidth_rad_s > 0;
}

inline constexpr dictionary::Row<ForceParams> kForceRows[] = {
    SERVOPNEU_ROW(ForceParams, 0, "force.target", "N, + towards larger positions", f32, -1e5, 1e5,
                  target_n, "force to hold in mode -3: (p_A - p_atm) A_A - (p_B - p_atm) A_B"),
    SERVOPNEU_ROW(ForceParams, 2, "force.ramp", "N/s", f32, 1, 1e7, ramp_n_s,
                  "rate of the force set value from the force at the press's start to the target"),
    SERVOPNEU_ROW(ForceParams, 4, "force.window", "N", f32, 0, 1e5, window_n,
                  "|F - target| that counts as force reached (statusword bit 10)"),
    SERVOPNEU_ROW(ForceParams, 6, "force.window_time", "ms", i32, 0, 60000, window_time_ms,
                  "time inside the force window, after the ramp, before bit 10"),
    SERVOPNEU_ROW(ForceParams, 8, "force.stroke", "nm", i32, 1000, 2e9, stroke_nm,
                  "permitted stroke from where the press began; beyond: fault 0xFF20"),
    SERVOPNEU_ROW(ForceParams, 10, "force.bandwidth", "rad/s", f32, 0.1, 1000, bandwidth_rad_s,
                  "bandwidth of the pressure-difference loop"),
    SERVOPNEU_ROW(ForceParams, 12, "force.integral_time", "ms, 0 = off", f32, 0, 1e5,
                  integral_time_ms, "integral time of the pressure-difference loop"),
    SERVOPNEU_ROW(ForceParams, 14, "force.filter", "ms, 0 = off", f32, 0, 1000, filter_ms,
                  "low-pass time constant of the measured force"),
};

}  // namespace servopneu::fw::unit
