#pragma once
// The actuator's parameter objects in the drivers block (holding 1440-): which actuator
// the unit drives (the proportional valve's DAC or the four on/off valves) and the on/off
// modulator's settings (firmware/drivers/onoff_modulator.hpp). Offsets 40-59 of the drivers
// block; each row's offset is permanent: append new rows at the end, never renumber.
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/drivers/onoff_modulator.hpp"

namespace servopneu::fw::drivers {

template <typename Real>
inline constexpr dictionary::Row<ActuatorConfig<Real>> kActuatorRows[] = {
    SERVOPNEU_ROW(ActuatorConfig<Real>, 40, "actuator_kind", "0 proportional, 1 onoff", i32, 0, 1,
                  kind,
                  "the actuator the unit drives: 0 the proportional valve (DAC), 1 the four "
                  "on/off valves (the DAC then stays at its closed centre, and the other way)"),
    SERVOPNEU_ROW(ActuatorConfig<Real>, 42, "onoff.scheme", "0 pwm, 1 multimode", i32, 0, 1,
                  onoff.scheme,
                  "on/off modulation: 0 three modes (extend, hold, retract), 1 five modes (one "
                  "valve open as a slow mode near zero)"),
    SERVOPNEU_ROW(ActuatorConfig<Real>, 44, "onoff.period", "ticks", i32, 1, 100,
                  onoff.period_ticks, "PWM period of the on/off valves in control ticks"),
    SERVOPNEU_ROW(ActuatorConfig<Real>, 46, "onoff.min_pulse", "us", i32, 0, 200000,
                  onoff.min_pulse_us,
                  "shortest opening or gap the valves follow (their switching time); shorter "
                  "pulses are stretched or dropped"),
    SERVOPNEU_ROW(ActuatorConfig<Real>, 48, "onoff.dead_zone", "1", f32, 0, 0.5, onoff.dead_zone,
                  "|u| below this holds (all four valves closed)"),
    SERVOPNEU_ROW(ActuatorConfig<Real>, 50, "onoff.slow_fraction", "1", f32, 0.05, 0.95,
                  onoff.slow_fraction,
                  "multimode: |u| at which the slow (one valve) mode is open all period"),
};

}  // namespace servopneu::fw::drivers
