#pragma once
// The measured position of an open-loop run, decoded by the firmware's own drivers from
// what the twin's sensors deliver, so x_meas_m is exactly what the controller would see.
#include "firmware/drivers/ssi_reader.hpp"
#include "sim/twin_hal.hpp"

namespace servopneu::sim {

class SensorReadout {
 public:
  explicit SensorReadout(const plant::AxisParams& params)
      : kind_(params.sensor.kind), resolution_m_(resolution_of(params.sensor)), hal_(params) {}

  // The first call powers the sensors up at the axis's position.
  void observe(const plant::AxisModel& axis) {
    if (!powered_) {
      hal_.power_up(axis);
      powered_ = true;
    } else {
      hal_.observe(axis);
    }
    if (kind_ == plant::PositionSensorKind::absolute_ssi) ssi_reader_.read(hal_);
  }

  double position_m() const {
    const double count = kind_ == plant::PositionSensorKind::absolute_ssi
                             ? static_cast<double>(ssi_reader_.last_count())
                             : static_cast<double>(hal_.quadrature_count());
    return count * resolution_m_;
  }

  // The twin's peripherals behind the readout (the pressure ADC, for the Python Twin).
  TwinHal& hal() { return hal_; }

  static double resolution_of(const plant::SensorParams& sensor) {
    switch (sensor.kind) {
      case plant::PositionSensorKind::incremental:
        return sensor.incremental_resolution_m;
      case plant::PositionSensorKind::absolute_ssi:
        return sensor.absolute_resolution_m;
      case plant::PositionSensorKind::fine_incremental:
        return sensor.fine_resolution_m;
    }
    return sensor.incremental_resolution_m;
  }

 private:
  plant::PositionSensorKind kind_;
  double resolution_m_;
  TwinHal hal_;
  fw::drivers::SsiReader ssi_reader_;
  bool powered_ = false;
};

}  // namespace servopneu::sim
