// Twin: the physics twin stepped from Python (a controller written in Python closes the
// loop on what the sensors report), the same model and sensor decoding as an open-loop run.
#include <cmath>
#include <memory>
#include <optional>

#include <pybind11/stl.h>

#include "plant/axis_model.hpp"
#include "plant/pressure_sensor.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_scenario.hpp"
#include "sim/sensor_readout.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

// A step longer than this would overflow the twin's per-step sensor samples at fast
// motion; a controller in the loop samples far more often anyway.
constexpr double kMaxStepS = 0.05;

class Twin {
 public:
  explicit Twin(const PyScenario& s) : scenario_(s.scenario) { reset(std::nullopt); }

  // At rest at position_m (default: the scenario's start, demand.from_mm for a closed
  // loop, input.start_position_mm otherwise), pressures in balance, sensors powered up.
  void reset(std::optional<double> position_m) {
    const double stroke_m = scenario_.axis.cylinder.stroke_m;
    const double x = position_m.value_or(scenario_.closed_loop ? scenario_.demand.from_m
                                                               : scenario_.input.start_position_m);
    if (!std::isfinite(x) || x < 0 || x > stroke_m)
      throw py::value_error("Twin.reset: position_m = " + std::to_string(x) +
                            " must lie within the stroke, 0 to " + std::to_string(stroke_m) + " m");
    axis_ = std::make_unique<plant::AxisModel>(scenario_.axis);
    axis_->reset_at_rest(x);
    sensor_ = std::make_unique<sim::SensorReadout>(scenario_.axis);
    command_v_ = 5.0;
    observe();
  }

  // Integrates dt_s with the valve at `valve_volts` (0..10 V, 5 V closed centre) held.
  void step(double dt_s, double valve_volts, std::uint8_t onoff_mask) {
    if (!std::isfinite(dt_s) || dt_s <= 0 || dt_s > kMaxStepS)
      throw py::value_error("Twin.step: dt = " + std::to_string(dt_s) + " s; allowed: (0, " +
                            std::to_string(kMaxStepS) + "] s");
    if (!std::isfinite(valve_volts) || valve_volts < 0 || valve_volts > 10)
      throw py::value_error("Twin.step: command = " + std::to_string(valve_volts) +
                            " V; allowed: 0 to 10 V (5 V closed centre)");
    plant::ActuatorCommand command;
    command.valve_volts = valve_volts;
    command.onoff_mask = onoff_mask;
    {
      py::gil_scoped_release release;
      axis_->advance(dt_s, command);
      observe();
    }
    command_v_ = valve_volts;
  }

  py::dict state() const {
    const auto& s = axis_->state();
    const auto out = axis_->outputs();
    py::dict d;
    d["t_s"] = s.time_s;
    d["x_m"] = s.x_m;
    d["v_m_s"] = s.v_m_s;
    d["a_m_s2"] = out.acceleration_m_s2;
    d["pa_pa"] = s.pa_pa;
    d["pb_pa"] = s.pb_pa;
    d["spool"] = s.spool;
    d["friction_n"] = out.friction_force_n;
    d["valve_cmd_v"] = command_v_;
    d["air_from_supply_kg"] = s.air_from_supply_kg;
    return d;
  }

  // What the unit's inputs would read: the decoded position, the pressure ADC (None
  // without pressure sensors).
  py::dict sensors() const {
    py::dict d;
    d["position_m"] = position_m_;
    d["pa_pa"] = pa_pa_ ? py::object(py::float_(*pa_pa_)) : py::object(py::none());
    d["pb_pa"] = pb_pa_ ? py::object(py::float_(*pb_pa_)) : py::object(py::none());
    return d;
  }

  double t_s() const { return axis_->state().time_s; }
  double position_m() const { return position_m_; }

 private:
  void observe() {
    sensor_->observe(*axis_);
    position_m_ = sensor_->position_m();
    std::uint16_t a = 0, b = 0;
    if (sensor_->hal().read_pressure_adc(a, b)) {
      pa_pa_ = plant::PressureSensor::pressure_pa(a);
      pb_pa_ = plant::PressureSensor::pressure_pa(b);
    } else {
      pa_pa_.reset();
      pb_pa_.reset();
    }
  }

  sim::Scenario scenario_;
  std::unique_ptr<plant::AxisModel> axis_;
  std::unique_ptr<sim::SensorReadout> sensor_;
  double position_m_ = 0;
  std::optional<double> pa_pa_, pb_pa_;
  double command_v_ = 5.0;
};

}  // namespace

void bind_twin(py::module_& m) {
  py::class_<Twin>(m, "Twin",
                   "The physics twin of a scenario's axis, stepped from Python: reset(), "
                   "step(dt, command_volts), state (truth), sensors (what a controller reads).")
      .def(py::init<const PyScenario&>(), py::arg("scenario"))
      .def("reset", &Twin::reset, py::arg("position_m") = py::none())
      .def("step", &Twin::step, py::arg("dt"), py::arg("command"), py::arg("onoff_mask") = 0)
      .def_property_readonly("state", &Twin::state)
      .def_property_readonly("sensors", &Twin::sensors)
      .def_property_readonly("t_s", &Twin::t_s)
      .def_property_readonly("position_m", &Twin::position_m, "the measured (decoded) position");
}

}  // namespace servopneu::python
