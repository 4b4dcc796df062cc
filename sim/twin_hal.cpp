#include "sim/twin_hal.hpp"

#include <cmath>
#include <span>

namespace servopneu::sim {

namespace {

// The AD420's 16-bit span onto the valve's 0-10 V input.
constexpr double kDacFullScaleV = 10.0;
constexpr double kDacMaxCode = 65535.0;

}  // namespace

TwinHal::TwinHal(const plant::AxisParams& params)
    : sensor_params_(params.sensor),
      incremental_(params.sensor),
      fine_(params.sensor),
      ssi_(params.sensor),
      // Each pressure sensor draws its own noise (seeds differ), reproducibly.
      pressure_a_(params.sensor.pressure_noise_pa, params.sensor.seed * 2654435761u + 1u),
      pressure_b_(params.sensor.pressure_noise_pa, params.sensor.seed * 2654435761u + 2u),
      sensor_reversed_(params.wiring.sensor_reversed),
      burst_engine_(params.sensor.seed * 2654435761u + 3u) {}

void TwinHal::power_up(const plant::AxisModel& axis) {
  const auto& s = axis.state();
  power_up_x_m_ = s.x_m;
  incremental_.reset(s.x_m);
  fine_.reset(s.x_m);
  ssi_.reset(s.time_s, s.x_m);
  decoder_.reset(incremental_.line_state(), static_cast<std::int32_t>(incremental_.count()));
  time_s_ = s.time_s;
  pa_pa_ = s.pa_pa;
  pb_pa_ = s.pb_pa;
}

void TwinHal::observe(const plant::AxisModel& axis) {
  const auto& s = axis.state();
  time_s_ = s.time_s;
  pa_pa_ = s.pa_pa;
  pb_pa_ = s.pb_pa;
  const plant::SensorFaultParams& fault = sensor_params_.fault;
  const bool fault_on = fault.active_at(s.time_s);
  const bool stuck = fault_on && fault.kind == plant::SensorFaultKind::stuck_line;
  ssi_.set_fault(stuck ? plant::SsiFault::stuck_line : plant::SsiFault::none);
  if (stuck) {
    // Both quadrature lines read high; the decoder judges that edge like any other.
    constexpr std::uint8_t kLinesHigh = 0b11;
    decoder_.on_ab(kLinesHigh);
    return;
  }
  if (frozen_ || (fault_on && fault.kind == plant::SensorFaultKind::frozen)) return;
  std::span<const plant::PositionSample> samples = axis.substep_positions();
  if (fault_on && fault.kind == plant::SensorFaultKind::noise_burst) {
    // One disturbance per period on the whole reading, as interference on the sensor
    // would shift it: the encoder then counts every edge of the jump, all of them legal.
    const double offset_m = fault.noise_m * burst_normal_(burst_engine_);
    noisy_samples_.assign(samples.begin(), samples.end());
    for (auto& sample : noisy_samples_) sample.x_m += offset_m;
    samples = noisy_samples_;
  }
  if (sensor_reversed_) {
    // Counting the wrong way (A/B swapped, transducer mounted reversed): the reading moves
    // opposite to the piston from where the sensor was powered up.
    if (samples.data() != noisy_samples_.data())
      noisy_samples_.assign(samples.begin(), samples.end());
    for (auto& sample : noisy_samples_) sample.x_m = 2 * power_up_x_m_ - sample.x_m;
    samples = noisy_samples_;
  }
  switch (sensor_params_.kind) {
    case plant::PositionSensorKind::incremental:
      incremental_.update(samples);
      for (const std::uint8_t ab : incremental_.transitions()) decoder_.on_ab(ab);
      break;
    case plant::PositionSensorKind::fine_incremental:
      fine_.update(samples);
      break;
    case plant::PositionSensorKind::absolute_ssi:
      ssi_.update(samples);
      break;
  }
}

plant::ActuatorCommand TwinHal::actuator_command() const {
  plant::ActuatorCommand command;
  command.valve_volts = valve_volts();
  command.onoff_mask = onoff_mask_;
  return command;
}

double TwinHal::valve_volts() const {
  return dac_code_ / kDacMaxCode * kDacFullScaleV;
}

std::uint32_t TwinHal::micros() const {
  return static_cast<std::uint32_t>(static_cast<std::uint64_t>(std::llround(time_s_ * 1e6)));
}

std::int32_t TwinHal::quadrature_count() const {
  if (sensor_params_.kind == plant::PositionSensorKind::fine_incremental)
    return static_cast<std::int32_t>(fine_.count());
  return decoder_.count();
}

std::uint32_t TwinHal::quadrature_illegal_transitions() const {
  return decoder_.illegal_transitions();
}

bool TwinHal::ssi_read_frame(std::uint32_t& raw_frame) {
  const auto frame = ssi_.read_frame(time_s_);
  if (!frame) return false;
  raw_frame = *frame;
  return true;
}

bool TwinHal::read_pressure_adc(std::uint16_t& code_a, std::uint16_t& code_b) {
  if (!sensor_params_.has_pressure_sensors) return false;
  code_a = pressure_a_.code(pa_pa_);
  code_b = pressure_b_.code(pb_pa_);
  return true;
}

}  // namespace servopneu::sim
