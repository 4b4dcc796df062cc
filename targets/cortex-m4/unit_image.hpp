#pragma once
// What the unit image does between the reset and the end of a run, independent of the
// peripherals (main_unit.cpp gives it the UARTs and the clock): PositioningUnit<float>
// with every law of the bank, its register map served by the RTU slave, the parameter
// store, and the lockstep sensor link. The host's copy of the unit (rtu_twin_bridge.cpp)
// uses the same actuator-frame builder, so that both sides report alike.
#include <bit>
#include <cstddef>
#include <cstdint>

#include "firmware/link/modbus_rtu_slave.hpp"
#include "firmware/link/twin_link.hpp"
#include "firmware/unit/plc/plc_holding.hpp"
#include "firmware/unit/positioning_unit.hpp"
#include "targets/cortex-m4/lockstep_hal.hpp"

namespace servopneu::target {

using ImageUnit = fw::unit::PositioningUnit<float>;

// The reply to a tick: what it put out and the PLC objects it ran with.
inline fw::link::twin::Actuators actuators_of(const ImageUnit& unit, const LockstepHal& hal,
                                              const fw::unit::PlcObjects& plc_used) {
  fw::link::twin::Actuators a;
  const auto& s = unit.snapshot();
  a.cycle = s.cycle;
  a.dac_code = hal.dac_code();
  a.onoff_mask = hal.onoff_mask();
  a.statusword = s.statusword;
  a.u_bits = std::bit_cast<std::uint32_t>(s.u);
  a.y_est_bits = std::bit_cast<std::uint32_t>(s.y_est_m);
  fw::unit::detail::encode_plc(plc_used, a.plc);
  return a;
}

// Carries out a pending holding-100 command on the store, outside the tick.
inline void persistence(ImageUnit& unit, fw::unit::ParameterStore& store) {
  using fw::unit::ParameterCommand;
  const ParameterCommand command = unit.take_parameter_command();
  if (command == ParameterCommand::save) {
    unit.finish_parameter_command(command, unit.save_parameters(store));
  } else if (command == ParameterCommand::load) {
    unit.finish_parameter_command(command, unit.load_parameters(store));
  }
}

}  // namespace servopneu::target
