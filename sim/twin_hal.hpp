#pragma once
// The hardware interface of firmware/hal.hpp backed by the physics twin: what the board's
// peripherals would deliver, made by the plant's sensor models. The quadrature decoder is
// the firmware's own driver, fed here edge by edge as the board's edge interrupt would.
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "firmware/drivers/quadrature_decoder.hpp"
#include "firmware/hal.hpp"
#include "plant/axis_model.hpp"
#include "plant/position_sensor.hpp"
#include "plant/pressure_sensor.hpp"

namespace servopneu::sim {

class TwinHal : public fw::Hal {
 public:
  explicit TwinHal(const plant::AxisParams& params);

  // Power-up at the axis's present position: counters start there (a homed axis).
  void power_up(const plant::AxisModel& axis);
  // After each advance(): the sensors follow the period's trajectory, the decoder counts
  // its edges, the clock moves to the axis's time. The scheduled sensor fault of
  // SensorParams::fault acts while its window is open.
  void observe(const plant::AxisModel& axis);

  // What the firmware last wrote, as the valve sees it.
  plant::ActuatorCommand actuator_command() const;
  double valve_volts() const;

  // Fault injection for tests and experiments.
  plant::SsiTransducer& ssi() { return ssi_; }
  // Feeds one raw A/B state to the decoder (a glitch on the lines).
  void inject_quadrature_state(std::uint8_t ab) { decoder_.on_ab(ab); }
  // Freezes the position the sensors report (a loose encoder head).
  void freeze_position(bool frozen) { frozen_ = frozen; }

  // fw::Hal
  std::uint32_t micros() const override;
  std::int32_t quadrature_count() const override;
  std::uint32_t quadrature_illegal_transitions() const override;
  bool ssi_read_frame(std::uint32_t& raw_frame) override;
  bool read_pressure_adc(std::uint16_t& code_a, std::uint16_t& code_b) override;
  void write_valve_dac(std::uint16_t code) override { dac_code_ = code; }
  void write_onoff_valves(std::uint8_t mask) override { onoff_mask_ = mask; }

  std::uint16_t dac_code() const { return dac_code_; }

 private:
  plant::SensorParams sensor_params_;
  plant::IncrementalEncoder incremental_;
  plant::FineIncrementalEncoder fine_;
  plant::SsiTransducer ssi_;
  plant::PressureSensor pressure_a_;
  plant::PressureSensor pressure_b_;
  fw::drivers::QuadratureDecoder decoder_;
  bool sensor_reversed_ = false;  // wiring fault: the reading mirrors about power-up
  double power_up_x_m_ = 0;
  double time_s_ = 0;
  double pa_pa_ = 0;
  double pb_pa_ = 0;
  bool frozen_ = false;
  std::mt19937 burst_engine_;
  std::normal_distribution<double> burst_normal_{0.0, 1.0};
  std::vector<plant::PositionSample> noisy_samples_;
  std::uint16_t dac_code_ = 32768;  // the closed centre until the firmware writes
  std::uint8_t onoff_mask_ = 0;
};

}  // namespace servopneu::sim
