#pragma once
// The small hardware interface the positioning unit talks to. The offline twin, the
// real-time twin and a microcontroller board each implement it; nothing else in
// firmware/ touches hardware. No heap, no exceptions: plain virtual calls.
#include <cstdint>

namespace servopneu::fw {

// Which position transducer the unit reads (the thesis's three).
enum class PositionSensorKind : std::uint8_t {
  incremental,       // LINIMIK MSA 320 class, 0.01 mm per count, quadrature A/B
  absolute_ssi,      // Balluff BTL-S101 class, 0.001 mm, Gray-coded SSI frame
  fine_incremental,  // 4 um period interpolated 1024-fold (~3.9 nm per count)
};

class Hal {
 public:
  // Monotonic time in microseconds (wraps after ~71 min; use differences).
  virtual std::uint32_t micros() const = 0;

  // Incremental sensors: the 4x quadrature counter maintained by the driver
  // (drivers/quadrature_decoder.hpp, fed by the edge interrupt or a timer in encoder mode)
  // and its running count of illegal A/B transitions.
  virtual std::int32_t quadrature_count() const = 0;
  virtual std::uint32_t quadrature_illegal_transitions() const = 0;

  // Absolute sensor: clock one SSI frame out of the transducer. Returns false when no
  // frame arrived (line dead); the frame is raw bits, MSB first, as clocked.
  virtual bool ssi_read_frame(std::uint32_t& raw_frame) = 0;

  // Optional chamber pressure sensors (12-bit ADC codes, 0-10 bar absolute full scale).
  // Returns false when the axis has no pressure sensors.
  virtual bool read_pressure_adc(std::uint16_t& code_a, std::uint16_t& code_b) = 0;

  // Proportional valve: 16-bit DAC code, 0 = 0 V, 65535 = 10 V, 32768 ~ 5 V closed centre.
  virtual void write_valve_dac(std::uint16_t code) = 0;

  // Second actuator kind: four 2/2 on/off valves, one bit each (drivers/onoff_valves.hpp).
  virtual void write_onoff_valves(std::uint8_t mask) = 0;

 protected:
  ~Hal() = default;
};

}  // namespace servopneu::fw
