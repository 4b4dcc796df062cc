// Unit: the firmware positioning unit (every law of the LawBank) and the twin in lockstep,
// one control period per step (sim/loop_step.hpp, as in a closed-loop run), with the PLC's
// side in Python: enable(), move_to(), fault_reset(), parameters by their dictionary names.
#include <cmath>
#include <memory>
#include <optional>

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "firmware/unit/plc/cia402_master.hpp"
#include "plant/axis_model.hpp"
#include "python/src/bindings.hpp"
#include "python/src/py_scenario.hpp"
#include "sim/loop_step.hpp"
#include "sim/twin_hal.hpp"
#include "sim/unit_setup.hpp"
#include "sim/unit_signals.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

using Row = std::remove_cvref_t<decltype(fw::unit::kParameterTable<float>[0])>;

const Row& parameter_row(const std::string& name) {
  for (const auto& row : fw::unit::kParameterTable<float>)
    if (name == row.name) return row;
  throw py::key_error("unknown unit parameter '" + name +
                      "' (Unit.parameters lists them; docs/plc.md, section parameters)");
}

class Unit {
 public:
  explicit Unit(const PyScenario& s) : scenario_(s.scenario) {
    columns_ = {"t_s", "valve_cmd_v", "x_m", "v_m_s", "pa_pa", "pb_pa"};
    sim::append_unit_signal_columns(columns_);
    reset();
  }

  // Power-up: the piston at rest at demand.from_mm, the unit configured from the scenario.
  void reset() {
    step_.reset();
    axis_ = std::make_unique<plant::AxisModel>(scenario_.axis);
    axis_->reset_at_rest(scenario_.demand.from_m);
    hal_ = std::make_unique<sim::TwinHal>(scenario_.axis);
    hal_->power_up(*axis_);
    unit_ = std::make_unique<sim::SimUnit>();
    sim::configure_unit(scenario_, *unit_);
    step_ = std::make_unique<sim::LoopStep>(*unit_, *hal_, *axis_, scenario_.run.period_s,
                                            scenario_.controller.computation_delay_s);
    master_ = fw::unit::Cia402Master{};
    command_ = Command::none;
    pending_.reset();
  }

  py::dict parameters() const {
    py::dict d;
    for (const auto& row : fw::unit::kParameterTable<float>)
      d[row.name] = row.get(unit_->parameters());
    return d;
  }
  double parameter(const std::string& name) const {
    return parameter_row(name).get(unit_->parameters());
  }

  // Written as the register map writes them: each value in its row's range, the set as a
  // whole through the unit's own checks, only while the drive is not enabled.
  void set_parameters(const py::dict& values) {
    auto next = unit_->parameters();
    for (const auto& [k, v] : values) {
      const std::string name = py::str(k);
      const Row& row = parameter_row(name);
      const double x = v.cast<double>();
      if (!fw::unit::value_in_range(row, x))
        throw py::value_error("unit parameter " + name + " = " + std::to_string(x) + ": allowed " +
                              std::to_string(row.min) + " to " + std::to_string(row.max) + " " +
                              row.unit +
                              (row.type == fw::dictionary::ParamType::i32 ? ", an integer" : ""));
      if (row.apply_preset) row.apply_preset(next, x);
      row.set(next, x);
    }
    if (!unit_->parameters_writable())
      throw std::runtime_error(
          "the unit refuses parameter writes while the drive is enabled; disable() first");
    if (!unit_->set_parameters(next))
      throw py::value_error(
          "the unit refused the parameters: they break a law's own rules or the limits "
          "(docs/control.md, e.g. s_k1 < s_k2, u0 < u_max)");
  }

  void enable() { command_ = Command::enable; }
  void disable() {
    command_ = Command::disable;
    pending_.reset();
  }
  void fault_reset() { command_ = Command::fault_reset; }

  // A set-point with the handshake of docs/plc.md, issued on the next periods once enabled.
  void move_to(double position_m, double velocity_m_s, double acceleration_m_s2) {
    const double stroke_m = scenario_.axis.cylinder.stroke_m;
    if (!std::isfinite(position_m) || position_m < 0 || position_m > stroke_m)
      throw py::value_error("Unit.move_to: position_m = " + std::to_string(position_m) +
                            " must lie within the stroke, 0 to " + std::to_string(stroke_m) + " m");
    if (!(velocity_m_s >= 0) || !(acceleration_m_s2 >= 0))
      throw py::value_error(
          "Unit.move_to: velocity and acceleration are >= 0 (0 = the unit's maximum)");
    fw::unit::MasterSetPoint sp;
    sp.target_position_nm = static_cast<std::int32_t>(std::llround(position_m * 1e9));
    sp.with_profile = velocity_m_s > 0 || acceleration_m_s2 > 0;
    sp.profile_velocity_um_s = static_cast<std::uint32_t>(std::llround(velocity_m_s * 1e6));
    sp.profile_acceleration_um_s2 =
        static_cast<std::uint32_t>(std::llround(acceleration_m_s2 * 1e6));
    sp.profile_deceleration_um_s2 = sp.profile_acceleration_um_s2;
    pending_ = sp;
    command_ = Command::enable;
  }

  // `periods` control periods; returns their rows (columns()) as an array.
  py::array_t<double> step(std::size_t periods) {
    py::array_t<double> rows({periods, columns_.size()});
    double* out = rows.mutable_data();
    {
      py::gil_scoped_release release;
      std::vector<double> row;
      for (std::size_t k = 0; k < periods; ++k) {
        (*step_)([this](sim::SimUnit& u) { plc_in(u); },
                 [&](const sim::SimUnit& u) {
                   row.clear();
                   const auto& s = axis_->state();
                   row.insert(row.end(),
                              {s.time_s, hal_->valve_volts(), s.x_m, s.v_m_s, s.pa_pa, s.pb_pa});
                   sim::append_unit_signals(u.snapshot(), row);
                   std::copy(row.begin(), row.end(), out + k * row.size());
                 });
      }
    }
    return rows;
  }

  py::dict state() const {
    const auto& s = axis_->state();
    const auto& snap = unit_->snapshot();
    py::dict d;
    d["t_s"] = s.time_s;
    d["x_m"] = s.x_m;
    d["v_m_s"] = s.v_m_s;
    d["pa_pa"] = s.pa_pa;
    d["pb_pa"] = s.pb_pa;
    d["x_meas_m"] = static_cast<double>(snap.x_meas_m);
    d["statusword"] = snap.statusword;
    d["error_code"] = static_cast<std::uint16_t>(snap.error_code);
    d["enabled"] = unit_->state() == fw::unit::DriveState::operation_enabled;
    d["target_reached"] = (snap.statusword & (1u << 10)) != 0;
    d["fault"] = (snap.statusword & (1u << 3)) != 0;
    return d;
  }

  const std::vector<std::string>& columns() const { return columns_; }

 private:
  enum class Command { none, enable, disable, fault_reset };

  // The PLC's objects before each tick, as the scenarios' virtual PLC writes them.
  void plc_in(sim::SimUnit& u) {
    using fw::unit::MasterProgress;
    fw::unit::PlcObjects plc = u.plc();
    const std::uint16_t sw = u.snapshot().statusword;
    switch (command_) {
      case Command::none:
        break;
      case Command::disable:
        if (master_.disable(sw, plc) != MasterProgress::busy) command_ = Command::none;
        break;
      case Command::fault_reset:
        if (master_.fault_reset(sw, plc) != MasterProgress::busy) command_ = Command::none;
        break;
      case Command::enable:
        if (master_.enable(sw, plc) != MasterProgress::done) break;
        if (master_.awaiting_acknowledge()) {
          master_.move(sw, issued_, plc);  // bit 4 drops once bit 12 answers
        } else if (pending_) {
          master_.move(sw, *pending_, plc);
          if (master_.awaiting_acknowledge()) {
            issued_ = *pending_;
            pending_.reset();
          }
        }
        break;
    }
    u.set_plc(plc);
  }

  sim::Scenario scenario_;
  std::vector<std::string> columns_;
  std::unique_ptr<plant::AxisModel> axis_;
  std::unique_ptr<sim::TwinHal> hal_;
  std::unique_ptr<sim::SimUnit> unit_;
  std::unique_ptr<sim::LoopStep> step_;
  fw::unit::Cia402Master master_;
  Command command_ = Command::none;
  std::optional<fw::unit::MasterSetPoint> pending_;
  fw::unit::MasterSetPoint issued_;
};

}  // namespace

void bind_unit(py::module_& m) {
  py::class_<Unit>(m, "Unit",
                   "The firmware positioning unit and its laws on the twin, one control period "
                   "per step; the PLC's commands from Python; parameters by dictionary name.")
      .def(py::init<const PyScenario&>(), py::arg("scenario"))
      .def("reset", &Unit::reset)
      .def_property_readonly("parameters", &Unit::parameters)
      .def("parameter", &Unit::parameter, py::arg("name"))
      .def("set_parameters", &Unit::set_parameters, py::arg("values"))
      .def("enable", &Unit::enable)
      .def("disable", &Unit::disable)
      .def("fault_reset", &Unit::fault_reset)
      .def("move_to", &Unit::move_to, py::arg("position_m"), py::arg("velocity_m_s") = 0.0,
           py::arg("acceleration_m_s2") = 0.0)
      .def("step", &Unit::step, py::arg("periods") = 1,
           "Runs control periods; returns their rows (columns: Unit.columns).")
      .def_property_readonly("state", &Unit::state)
      .def_property_readonly("columns", &Unit::columns);
}

}  // namespace servopneu::python
