#pragma once
// The MCU's Hal in lockstep with a twin: each tick's sensor readings are the ones the twin
// sent for it over the sensor link (firmware/link/twin_link.hpp), the valve outputs go
// back with the tick's reply. micros() is the twin's tick time, so the unit's timing and
// monitors run on the period the twin advances, however slowly qemu steps (the tick's own
// cost is timed on the SysTick instead). The same class runs in the host's copy of the
// unit (tests/firmware/rtu_twin_bridge.cpp), fed the same frames.
#include <cstdint>

#include "firmware/hal.hpp"
#include "firmware/link/twin_link.hpp"

namespace servopneu::target {

class LockstepHal final : public fw::Hal {
 public:
  void set(const fw::link::twin::Sensors& s) { s_ = s; }

  std::uint32_t micros() const override { return s_.time_us; }
  std::int32_t quadrature_count() const override { return s_.quadrature_count; }
  std::uint32_t quadrature_illegal_transitions() const override { return s_.quadrature_illegal; }
  bool ssi_read_frame(std::uint32_t& raw_frame) override {
    raw_frame = s_.ssi_raw;
    return s_.ssi_ok;
  }
  bool read_pressure_adc(std::uint16_t& code_a, std::uint16_t& code_b) override {
    code_a = s_.pa_code;
    code_b = s_.pb_code;
    return s_.has_pressures;
  }
  void write_valve_dac(std::uint16_t code) override { dac_code_ = code; }
  void write_onoff_valves(std::uint8_t mask) override { onoff_mask_ = mask; }

  std::uint16_t dac_code() const { return dac_code_; }
  std::uint8_t onoff_mask() const { return onoff_mask_; }

 private:
  fw::link::twin::Sensors s_{};
  std::uint16_t dac_code_ = 32768;
  std::uint8_t onoff_mask_ = 0;
};

}  // namespace servopneu::target
