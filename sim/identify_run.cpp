#include "sim/identify_run.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "firmware/unit/axis_io.hpp"
#include "plant/axis_model.hpp"
#include "plant/valve_sizes.hpp"
#include "sim/axis_model_json.hpp"
#include "sim/twin_hal.hpp"

namespace servopneu::sim {

namespace {

using Model = fw::control::PneumaticAxisModel<IdentifyReal>;

constexpr double kMaxDurationS = 120.0;

fw::PositionSensorKind firmware_sensor(plant::PositionSensorKind kind) {
  switch (kind) {
    case plant::PositionSensorKind::incremental:
      return fw::PositionSensorKind::incremental;
    case plant::PositionSensorKind::absolute_ssi:
      return fw::PositionSensorKind::absolute_ssi;
    case plant::PositionSensorKind::fine_incremental:
      return fw::PositionSensorKind::fine_incremental;
  }
  return fw::PositionSensorKind::incremental;
}

// Geometry and gas of an axis as the model describes them.
Model geometry_model(const plant::AxisParams& axis) {
  Model m;
  m.bore_m = axis.cylinder.bore_m;
  m.rod_m = axis.cylinder.kind == plant::CylinderKind::rodless ? 0.0 : axis.cylinder.rod_m;
  m.stroke_m = axis.cylinder.stroke_m;
  m.dead_volume_a_m3 = axis.cylinder.dead_volume_a_m3;
  m.dead_volume_b_m3 = axis.cylinder.dead_volume_b_m3;
  m.supply_pa = axis.gas.supply_pressure_pa;
  m.atmospheric_pa = axis.gas.atmospheric_pressure_pa;
  m.valve_critical_ratio = axis.valve.proportional.critical_ratio;
  m.valve_conductance_m3_per_s_pa = axis.valve.proportional.sonic_conductance_max_m3_per_s_pa;
  m.temperature_k = axis.gas.temperature_k;
  return m;
}

// The twin with the unit's own sensor and valve drivers (the same calibration as the
// closed loop), stepped period by period: what the routine meets, and what the host-side
// truth measurements below drive with perfect knowledge of the state.
class TwinWithUnitIo {
 public:
  TwinWithUnitIo(const Scenario& scenario, double start_m)
      : scenario_(scenario), axis_(scenario.axis), hal_(scenario.axis) {
    axis_.reset_at_rest(start_m);
    hal_.power_up(axis_);
    const UnitParameters& params = scenario.controller.unit;
    io_cfg_.sensor = firmware_sensor(scenario.axis.sensor.kind);
    io_cfg_.position_offset_nm = params.unit.position_offset_nm;
    fw::drivers::ValveDacConfig<IdentifyReal> dac;
    dac.null_v = params.valve.null_v;
    dac.gain = params.valve.gain;
    dac.u_limit = params.valve.u_limit;
    io_.configure(dac, params.ssi);
    previous_ = hal_.actuator_command();
  }

  fw::commissioning::CommissioningInput<IdentifyReal> read() {
    const auto reading = io_.read(hal_, io_cfg_);
    fw::commissioning::CommissioningInput<IdentifyReal> in;
    in.time_us = hal_.micros();
    in.position_m = reading.position_m;
    in.has_pressures = reading.has_pressures;
    in.pa_pa = reading.pa_pa;
    in.pb_pa = reading.pb_pa;
    return in;
  }

  // Sends u and advances one period; as in the closed loop the new command reaches the
  // valve after the computation delay.
  void write_and_advance(double u) {
    io_.write_valve(hal_, u);
    const double period_s = scenario_.run.period_s;
    const double delay_s = std::min(scenario_.controller.computation_delay_s, period_s);
    const plant::ActuatorCommand command = hal_.actuator_command();
    if (delay_s > 0) {
      axis_.advance(delay_s, previous_);
      hal_.observe(axis_);
    }
    if (period_s - delay_s > 0) {
      axis_.advance(period_s - delay_s, command);
      hal_.observe(axis_);
    }
    previous_ = command;
  }

  const plant::AxisState& state() const { return axis_.state(); }
  double valve_volts() const { return hal_.valve_volts(); }

  // The twin's true air-spring stiffness in its present state, linearized about it:
  // K = n (p_a A_a^2 / V_a + p_b A_b^2 / V_b), n the twin's polytropic exponent (1 for the
  // isothermal gas), its own areas and chamber volumes at its position.
  double air_spring_stiffness_n_per_m() const {
    const auto& gas = scenario_.axis.gas;
    const double n = gas.model == plant::ThermoModel::isothermal ? 1.0 : gas.alpha;
    const auto& s = axis_.state();
    const double aa = axis_.area_a_m2();
    const double ab = axis_.area_b_m2();
    return n * (s.pa_pa * aa * aa / axis_.volume_a_m3(s.x_m) +
                s.pb_pa * ab * ab / axis_.volume_b_m3(s.x_m));
  }

 private:
  const Scenario& scenario_;
  plant::AxisModel axis_;
  TwinHal hal_;
  fw::unit::UnitConfig<IdentifyReal> io_cfg_;
  fw::unit::AxisIo<IdentifyReal> io_;
  plant::ActuatorCommand previous_;
};

// The twin's own velocity gain at the routine's test speeds, measured host side: each
// command the velocity runs held, from rest at the run's start (15 % or 85 % of the range)
// on a fresh twin, its TRUE mean speed between 35 % and 65 % (the stretch the routine
// times); the slope of speed against command through these points, rescaled like the
// model's K_v with the twin's true overlap. It is what the twin really delivers per
// command at those speeds; the linearized model's K_v (both chambers at mid-pressure)
// is reported beside it. 0 when fewer than two commands reach the stretch.
double twin_velocity_gain(const Scenario& scenario, const Commissioning::Figures& f, int direction,
                          double soft_min_m, double soft_max_m) {
  const auto at = [&](double fraction) {
    return soft_min_m + fraction * (soft_max_m - soft_min_m);
  };
  const double dir = direction;
  const double start_m = at(direction > 0 ? 0.15 : 0.85);
  const double begin_m = at(direction > 0 ? 0.35 : 0.65);
  const double end_m = at(direction > 0 ? 0.65 : 0.35);
  const double* commands = direction > 0 ? f.command_positive : f.command_negative;
  double su = 0, sv = 0, suu = 0, suv = 0;
  int n = 0;
  for (int level = 0; level < Commissioning::kLevels; ++level) {
    const double u = commands[level];
    if (u * dir <= 0) continue;
    TwinWithUnitIo twin(scenario, start_m);
    double t_begin = -1, x_begin = 0;
    const double limit_s = 10.0;
    for (double t = 0; t < limit_s; t += scenario.run.period_s) {
      const auto& s = twin.state();
      if (t_begin < 0 && dir * (s.x_m - begin_m) >= 0) {
        t_begin = s.time_s;
        x_begin = s.x_m;
      }
      if (t_begin >= 0 && dir * (s.x_m - end_m) >= 0) {
        const double v = (s.x_m - x_begin) / (s.time_s - t_begin);
        su += u;
        sv += v;
        suu += u * u;
        suv += u * v;
        ++n;
        break;
      }
      twin.write_and_advance(u);
    }
  }
  const double det = n * suu - su * su;
  if (n < 2 || det == 0) return 0;
  return (n * suv - su * sv) / det * (1 - scenario.axis.valve.proportional.overlap);
}

// The twin's steady speed at command u: its speed once it no longer changes (within 0.1 %
// over 0.25 s, three times in a row: with a chamber's time constant of 5 s that is within
// 2 % of the end value). The steady state does not depend on the chamber volumes (the flows
// then only follow the volumes' growth), so it is measured host side on the same twin with
// a stroke long enough to reach it, started from rest where the routine's run starts
// (towards the cap: as far from the cap as that start is from the head end, so the feeding
// chamber is the same). 0 if it never settles.
double twin_steady_speed(const Scenario& scenario, double u, int direction, double start_m) {
  Scenario longer = scenario;
  const double stroke_m = scenario.axis.cylinder.stroke_m;
  const double long_stroke_m = 20 * stroke_m;
  longer.axis.cylinder.stroke_m = long_stroke_m;
  const double from_m = direction > 0 ? start_m : start_m + (long_stroke_m - stroke_m);
  TwinWithUnitIo twin(longer, from_m);
  const double period_s = scenario.run.period_s;
  const int window = std::max(1, static_cast<int>(std::lround(0.25 / period_s)));
  double last_speed = 0, x_window = twin.state().x_m;
  int steady = 0;
  for (int k = 1; k * period_s < 120.0; ++k) {
    twin.write_and_advance(u);
    const double x = twin.state().x_m;
    if (x < 0.01 * stroke_m || x > long_stroke_m - 0.01 * stroke_m) return 0;
    if (k % window != 0) continue;
    const double speed = (x - x_window) / (window * period_s);
    x_window = x;
    steady = speed * direction > 0 && std::fabs(speed - last_speed) < 1e-3 * std::fabs(speed)
                 ? steady + 1
                 : 0;
    last_speed = speed;
    if (steady >= 3) return speed;
  }
  return 0;
}

// The steady velocity gain per direction: the slope of the twin's steady speed against the
// commands the routine's velocity runs held, rescaled like the model's K_v with the twin's
// true overlap.
double twin_steady_velocity_gain(const Scenario& scenario, const Commissioning::Figures& f,
                                 int direction, double soft_min_m, double soft_max_m) {
  const double start_m = soft_min_m + (direction > 0 ? 0.15 : 0.85) * (soft_max_m - soft_min_m);
  const double* commands = direction > 0 ? f.command_positive : f.command_negative;
  double su = 0, sv = 0, suu = 0, suv = 0;
  int n = 0;
  for (int level = 0; level < Commissioning::kLevels; ++level) {
    const double u = commands[level];
    if (u * direction <= 0) continue;
    const double v = twin_steady_speed(scenario, u, direction, start_m);
    if (v == 0) continue;
    su += u;
    sv += v;
    suu += u * u;
    suv += u * v;
    ++n;
  }
  const double det = n * suu - su * su;
  if (n < 2 || det == 0) return 0;
  return (n * suv - su * sv) / det * (1 - scenario.axis.valve.proportional.overlap);
}

nlohmann::json compare(double identified, double truth) {
  nlohmann::json j{{"identified", identified}, {"true", truth}};
  j["relative_error"] = truth != 0 ? nlohmann::json((identified - truth) / std::fabs(truth))
                                   : nlohmann::json(nullptr);
  return j;
}

nlohmann::json figures_json(const Scenario& scenario, const CommissioningResult& r,
                            const std::vector<double>& rest_stiffness_n_per_m, double soft_min_m,
                            double soft_max_m) {
  const auto& f = r.figures;
  std::vector<double> positions;
  for (const auto& p : f.frequency) positions.push_back(p.position_m);
  const nlohmann::json truth = true_axis_values(scenario, positions);
  const double true_mass_kg = truth["moving_mass_kg"];
  nlohmann::json j;
  j["has_pressure_sensors"] = f.has_pressures;
  j["movement_test_travel_m"] = f.movement_test_travel_m;
  j["moving_mass_kg"] = compare(f.moving_mass_kg, truth["moving_mass_kg"]);
  j["moving_mass_kg"]["from"] = f.mass_from_pressures ? "pressure force" : "natural frequency";
  j["valve_overlap"] = compare(f.overlap, truth["valve_overlap"]);
  j["valve_overlap_positive"] = compare(f.overlap_positive, truth["valve_overlap"]);
  j["valve_overlap_negative"] = compare(f.overlap_negative, truth["valve_overlap"]);
  // The twin's valve closes at 5 V exactly: its true null offset is 0 (no relative error).
  j["valve_null_offset"] = compare(f.null_offset, 0.0);
  j["breakaway_command_positive"] = f.breakaway_command_positive;
  j["breakaway_command_negative"] = f.breakaway_command_negative;
  j["breakaway_friction_n"] = compare(f.breakaway_friction_n, truth["static_friction_n"]);
  if (f.has_pressures) {
    j["coulomb_friction_n"] = compare(f.coulomb_friction_n, truth["coulomb_friction_n"]);
    j["viscous_friction_n_s_per_m"] =
        compare(f.viscous_friction_n_s_per_m, truth["viscous_friction_n_s_per_m"]);
    j["load_force_n"] = f.load_force_n;
  }
  // Truth: the twin's steady speed per command at the routine's commands
  // (twin_steady_velocity_gain): what the model's K_v is. Beside it the mean speed from
  // rest over the routine's timed stretch on a fresh twin (the earlier truth: a transient
  // from mid-pressure chambers, which the routine never starts from) and the linearized
  // model's K_v with the true parameters.
  const double kv_pos = twin_steady_velocity_gain(scenario, f, 1, soft_min_m, soft_max_m);
  const double kv_neg = twin_steady_velocity_gain(scenario, f, -1, soft_min_m, soft_max_m);
  const double kv_linear = truth["velocity_gain_linearized_m_s"];
  j["velocity_gain_positive_m_s"] = compare(f.velocity_gain_positive_m_s, kv_pos);
  j["velocity_gain_negative_m_s"] = compare(f.velocity_gain_negative_m_s, kv_neg);
  j["velocity_gain_positive_m_s"]["from_rest_stretch"] =
      twin_velocity_gain(scenario, f, 1, soft_min_m, soft_max_m);
  j["velocity_gain_negative_m_s"]["from_rest_stretch"] =
      twin_velocity_gain(scenario, f, -1, soft_min_m, soft_max_m);
  j["velocity_gain_m_s"] = compare(
      (f.velocity_gain_positive_m_s + f.velocity_gain_negative_m_s) / 2, (kv_pos + kv_neg) / 2);
  j["velocity_gain_m_s"]["linearized_model"] = kv_linear;
  nlohmann::json levels = nlohmann::json::array();
  for (int i = 0; i < Commissioning::kLevels; ++i) {
    levels.push_back(
        {{"command", f.command_positive[i]}, {"velocity_m_s", f.velocity_positive_m_s[i]}});
    levels.push_back(
        {{"command", f.command_negative[i]}, {"velocity_m_s", f.velocity_negative_m_s[i]}});
  }
  j["velocity_levels"] = levels;
  // The model's valve conductance against the twin's own (its valve size's).
  j["valve_conductance_m3_per_s_pa"] =
      compare(r.model.valve_conductance_m3_per_s_pa,
              scenario.axis.valve.proportional.sonic_conductance_max_m3_per_s_pa);
  j["max_acceleration_m_s2"] = f.max_acceleration_m_s2;
  j["max_deceleration_m_s2"] = f.max_deceleration_m_s2;
  nlohmann::json points = nlohmann::json::array();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    // Truth: the twin's own air spring at rest where the response starts (its pressures
    // then, linearized) with its true moving mass: the frequency the axis rings at there.
    // The model's figure with both chambers at mid-pressure is written beside it.
    const double k_rest = i < rest_stiffness_n_per_m.size() ? rest_stiffness_n_per_m[i] : 0.0;
    const double wn_rest = k_rest > 0 ? std::sqrt(k_rest / true_mass_kg) : 0.0;
    nlohmann::json p = compare(f.frequency[i].natural_frequency_rad_s, wn_rest);
    p["mid_pressure_model"] = truth["natural_frequency_rad_s"][i];
    p["position_m"] = positions[i];
    if (f.has_pressures) p["stiffness_n_per_m"] = compare(f.frequency[i].stiffness_n_per_m, k_rest);
    points.push_back(p);
  }
  j["natural_frequency"] = points;
  return j;
}

}  // namespace

Model true_axis_model(const Scenario& scenario) {
  const plant::AxisParams& a = scenario.axis;
  Model m = geometry_model(a);
  m.moving_mass_kg = a.moving_mass_total_kg();
  m.valve_overlap = a.valve.proportional.overlap;
  m.friction_n = a.friction.coulomb_n;
  m.static_friction_n = a.friction.static_n;
  m.polytropic_index = a.gas.model == plant::ThermoModel::isothermal ? 1.0 : a.gas.alpha;
  return m;
}

fw::commissioning::CommissioningConfig<IdentifyReal> commissioning_config(
    const Scenario& scenario) {
  fw::commissioning::CommissioningConfig<IdentifyReal> cfg;
  plant::AxisParams datasheet;
  if (!plant::axis_preset(scenario.axis.preset, datasheet)) datasheet = scenario.axis;
  datasheet.gas.supply_pressure_pa = scenario.axis.gas.supply_pressure_pa;
  datasheet.gas.atmospheric_pressure_pa = scenario.axis.gas.atmospheric_pressure_pa;
  // The valve on the nameplate: its size's data-sheet conductance (the twin's own may differ).
  plant::select_proportional_valve_size(scenario.axis.valve.proportional.size,
                                        datasheet.valve.proportional);
  cfg.nominal = geometry_model(datasheet);  // mass, overlap, friction: firmware defaults
  const auto& unit = scenario.controller.unit.unit;
  cfg.soft_min_m = unit.soft_limit_min_nm * 1e-9;
  cfg.soft_max_m = unit.soft_limit_max_nm * 1e-9;
  cfg.period_s = scenario.run.period_s;
  return cfg;
}

const std::vector<std::string>& identify_columns() {
  static const std::vector<std::string> columns{"t_s",   "u",      "valve_cmd_v", "x_m",
                                                "v_m_s", "pa_pa",  "pb_pa",       "x_meas_m",
                                                "phase", "status", "error_code"};
  return columns;
}

nlohmann::json true_axis_values(const Scenario& scenario,
                                const std::vector<double>& frequency_positions_m) {
  const Model m = true_axis_model(scenario);
  const auto& friction = scenario.axis.friction;
  nlohmann::json j{{"moving_mass_kg", m.moving_mass_kg},
                   {"valve_overlap", m.valve_overlap},
                   {"static_friction_n", friction.static_n},
                   {"coulomb_friction_n", friction.coulomb_n},
                   {"viscous_friction_n_s_per_m", friction.viscous_n_s_per_m}};
  const auto& unit = scenario.controller.unit.unit;
  const double mid_m = (unit.soft_limit_min_nm + unit.soft_limit_max_nm) * 0.5e-9;
  j["velocity_gain_linearized_m_s"] = fw::control::operating_point(m, mid_m).velocity_gain_m_s;
  nlohmann::json wn = nlohmann::json::array();
  nlohmann::json k = nlohmann::json::array();
  for (double x : frequency_positions_m) {
    const auto op = fw::control::operating_point(m, x);
    wn.push_back(op.natural_frequency_rad_s);
    k.push_back(op.stiffness_n_per_m);
  }
  j["natural_frequency_rad_s"] = wn;
  j["stiffness_n_per_m"] = k;
  return j;
}

IdentifyOutcome run_identify(const Scenario& scenario, TraceSink& trace,
                             const IdentifyRepeat& repeat) {
  if (trace.columns() != identify_columns())
    throw std::logic_error("run_identify: the trace needs identify_columns()");
  TwinWithUnitIo twin(scenario, scenario.demand.from_m);
  Commissioning routine;
  const auto cfg = commissioning_config(scenario);

  const double period_s = scenario.run.period_s;
  const double duration_s = std::min(std::max(scenario.run.duration_s, period_s), kMaxDurationS);
  const auto periods = static_cast<std::size_t>(std::llround(duration_s / period_s));
  const auto pause =
      static_cast<std::size_t>(std::llround(std::max(repeat.pause_s, 0.0) / period_s));
  const auto row = [&](const fw::commissioning::CommissioningInput<IdentifyReal>& in, double u) {
    const auto& s = twin.state();
    trace.add_row({s.time_s, u, twin.valve_volts(), s.x_m, s.v_m_s, s.pa_pa, s.pb_pa, in.position_m,
                   static_cast<double>(routine.phase()), static_cast<double>(routine.status()),
                   static_cast<double>(routine.result().error)});
  };
  // The twin's air spring on the first driving tick of each response (host side, truth).
  std::vector<double> rest_stiffness(Commissioning::kPoints, 0.0);
  const auto note_rest = [&] {
    if (!routine.response_driving()) return;
    const int point = routine.response_point();
    if (point >= 0 && point < Commissioning::kPoints && rest_stiffness[point] == 0)
      rest_stiffness[point] = twin.air_spring_stiffness_n_per_m();
  };
  auto run_cfg = cfg;
  for (int run = 0; run < std::max(repeat.runs, 1); ++run) {
    if (run > 0) {
      const bool done = routine.status() == fw::commissioning::CommissioningStatus::done;
      if (!done && routine.result().error != fw::commissioning::CommissioningError::aborted) break;
      // As the unit does: the next run starts from the model the last one identified.
      if (done) run_cfg.nominal = routine.result().model;
      for (std::size_t k = 0; k < pause; ++k) {
        const auto in = twin.read();
        row(in, Commissioning::safe_command());
        twin.write_and_advance(Commissioning::safe_command());
      }
    }
    routine.start(run_cfg);
    std::fill(rest_stiffness.begin(), rest_stiffness.end(), 0.0);
    const bool last = run + 1 >= std::max(repeat.runs, 1);
    const auto abort_at = static_cast<std::size_t>(std::llround(repeat.abort_after_s / period_s));
    for (std::size_t k = 0; k < periods; ++k) {
      if (!last && abort_at > 0 && k == abort_at) {
        routine.abort();
        break;
      }
      const auto in = twin.read();
      const double u = routine.step(in);
      note_rest();
      row(in, u);
      if (routine.status() != fw::commissioning::CommissioningStatus::running) break;
      twin.write_and_advance(u);
    }
    if (routine.status() == fw::commissioning::CommissioningStatus::running) routine.abort();
  }

  IdentifyOutcome out;
  out.result = routine.result();
  const auto& r = out.result;
  nlohmann::json j;
  j["scenario"] = scenario.source;
  j["status"] = r.status == fw::commissioning::CommissioningStatus::done ? "done" : "error";
  j["error_code"] = static_cast<std::uint16_t>(r.error);
  j["error_text"] = fw::commissioning::error_text(r.error);
  j["duration_s"] = twin.state().time_s;
  // Figures only from a finished routine: a stopped one has measured nothing further.
  if (r.status == fw::commissioning::CommissioningStatus::done)
    j["figures"] = figures_json(scenario, r, rest_stiffness, cfg.soft_min_m, cfg.soft_max_m);
  else
    j["figures"] = {{"movement_test_travel_m", r.figures.movement_test_travel_m}};
  if (r.status == fw::commissioning::CommissioningStatus::done)
    j["model"] = axis_model_json(r.model);
  out.identified = j;
  return out;
}

}  // namespace servopneu::sim
