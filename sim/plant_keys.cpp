// Scenario keys of the physics twin: every parameter of the presets can be overridden.
// Ranges are physical plausibility limits of the model (not tuning limits).
#include "plant/axis_params.hpp"
#include "plant/valve_sizes.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

namespace {

using plant::AxisParams;

KeySpec valve_size_key() {
  KeySpec k;
  k.path = "valve.size";
  k.type = KeyType::choice;
  k.help =
      "proportional valve size; sets valve.sonic_conductance_m3_per_s_pa and valve.critical_ratio "
      "from its table";
  for (const auto& size : plant::proportional_valve_sizes()) k.choices.push_back(size.name);
  k.apply = [](Scenario& s, const KeyValue& v) {
    plant::select_proportional_valve_size(v.text, s.axis.valve.proportional);
  };
  k.read = [](const Scenario& s) -> nlohmann::json { return s.axis.valve.proportional.size; };
  return k;
}

KeySpec preset_key() {
  KeySpec k;
  k.path = "axis.preset";
  k.type = KeyType::choice;
  k.help = "reference axis whose parameters are the defaults (applied before every other key)";
  k.choices = plant::axis_preset_names();
  k.apply = [](Scenario& s, const KeyValue& v) { plant::axis_preset(v.text, s.axis); };
  k.read = [](const Scenario& s) -> nlohmann::json { return s.axis.preset; };
  return k;
}

KeySpec supply_key() {
  KeySpec k = number_key("supply.pressure_bar_gauge", "bar", "supply pressure above atmosphere",
                         0.0, 10.0, nullptr, true);
  k.apply = [](Scenario& s, const KeyValue& v) {
    s.axis.gas.supply_pressure_pa = v.number * 1e5 + s.axis.gas.atmospheric_pressure_pa;
  };
  k.read = [](const Scenario& s) -> nlohmann::json {
    return (s.axis.gas.supply_pressure_pa - s.axis.gas.atmospheric_pressure_pa) / 1e5;
  };
  return k;
}

}  // namespace

void add_plant_keys(std::vector<KeySpec>& keys) {
  // The preset comes first: the loader applies keys in table order.
  keys.push_back(preset_key());
  auto num = [&keys](std::string path, std::string unit, std::string help, double min, double max,
                     NumberRef ref, bool min_exclusive = false) {
    keys.push_back(number_key(std::move(path), std::move(unit), std::move(help), min, max,
                              std::move(ref), min_exclusive));
  };

  // [axis]: load
  num("axis.payload_kg", "kg", "moving payload on the rod", 0, 50,
      [](Scenario& s) -> double& { return s.axis.load.payload_kg; });
  // A payload the unit is not told (the robustness of a law set up for another load).
  num("axis.payload_told_kg", "kg, -1 = axis.payload_kg",
      "payload the unit's nominal axis model is given; the twin carries axis.payload_kg", -1, 50,
      [](Scenario& s) -> double& { return s.payload_told_kg; });
  num("axis.inclination_deg", "deg", "0 horizontal, 90 vertical with the rod up", 0, 90,
      [](Scenario& s) -> double& { return s.axis.load.inclination_deg; });
  num("axis.spring_n_per_m", "N/m", "spring load stiffness", 0, 1e6,
      [](Scenario& s) -> double& { return s.axis.load.spring_n_per_m; });
  // A spring the unit is told otherwise (the robustness of a law set up for another load).
  num("axis.spring_told_n_per_m", "N/m, -1 = axis.spring_n_per_m",
      "spring rate the unit is told (product_smc.load.*); 0: told of no spring, nor its preload; "
      "the twin carries axis.spring_n_per_m",
      -1, 1e6, [](Scenario& s) -> double& { return s.spring_told_n_per_m; });
  num("axis.spring_preload_n", "N", "spring force at spring_rest_position_m (+ pushes to -x)", -1e5,
      1e5, [](Scenario& s) -> double& { return s.axis.load.spring_preload_n; });
  num("axis.spring_rest_position_m", "m", "position where the spring force equals the preload", -10,
      10, [](Scenario& s) -> double& { return s.axis.load.spring_rest_position_m; });
  num("axis.viscous_load_n_s_per_m", "N s/m", "external viscous damping d (thesis eq. 3.5)", 0, 1e5,
      [](Scenario& s) -> double& { return s.axis.load.viscous_load_n_s_per_m; });
  keys.push_back(points_key("axis.external_force_n", "N",
                            "external force on the piston, +x direction, piecewise linear in time",
                            -1e5, 1e5, [](Scenario& s) -> std::vector<std::pair<double, double>>& {
                              return s.axis.load.external_force_n;
                            }));

  // [cylinder]
  keys.push_back(choice_key<plant::CylinderKind>(
      "cylinder.kind", "single-rod (A_b = A_a - rod area) or rodless (A_a = A_b)",
      {{"single_rod", plant::CylinderKind::single_rod}, {"rodless", plant::CylinderKind::rodless}},
      [](Scenario& s) -> plant::CylinderKind& { return s.axis.cylinder.kind; }));
  num(
      "cylinder.bore_m", "m", "piston diameter", 0, 0.5,
      [](Scenario& s) -> double& { return s.axis.cylinder.bore_m; }, true);
  num("cylinder.rod_m", "m", "rod diameter (single-rod only)", 0, 0.5,
      [](Scenario& s) -> double& { return s.axis.cylinder.rod_m; });
  num(
      "cylinder.stroke_m", "m", "stroke L", 0, 5,
      [](Scenario& s) -> double& { return s.axis.cylinder.stroke_m; }, true);
  num(
      "cylinder.dead_volume_a_m3", "m^3", "dead volume of chamber A with its tubing", 0, 1e-2,
      [](Scenario& s) -> double& { return s.axis.cylinder.dead_volume_a_m3; }, true);
  num(
      "cylinder.dead_volume_b_m3", "m^3", "dead volume of chamber B with its tubing", 0, 1e-2,
      [](Scenario& s) -> double& { return s.axis.cylinder.dead_volume_b_m3; }, true);
  num(
      "cylinder.moving_mass_kg", "kg", "piston, rod and carriage without payload", 0, 100,
      [](Scenario& s) -> double& { return s.axis.cylinder.moving_mass_kg; }, true);
  num("cylinder.end_stop_stiffness_n_per_m", "N/m", "end stop contact stiffness", 1e3, 1e10,
      [](Scenario& s) -> double& { return s.axis.cylinder.end_stop_stiffness_n_per_m; });
  num("cylinder.end_stop_damping_n_s_per_m", "N s/m", "end stop contact damping", 0, 1e7,
      [](Scenario& s) -> double& { return s.axis.cylinder.end_stop_damping_n_s_per_m; });

  // [supply] and [gas]
  num("supply.atmospheric_pressure_pa", "Pa", "ambient (exhaust) pressure", 5e4, 1.2e5,
      [](Scenario& s) -> double& { return s.axis.gas.atmospheric_pressure_pa; });
  keys.push_back(supply_key());  // after the atmosphere: gauge is relative to it
  num("supply.temperature_k", "K", "air temperature", 200, 400,
      [](Scenario& s) -> double& { return s.axis.gas.temperature_k; });
  keys.push_back(choice_key<plant::ThermoModel>(
      "gas.model", "chamber thermodynamics: polytropic (Richer & Hurmuzlu) or isothermal (thesis)",
      {{"polytropic", plant::ThermoModel::polytropic},
       {"isothermal", plant::ThermoModel::isothermal}},
      [](Scenario& s) -> plant::ThermoModel& { return s.axis.gas.model; }));
  num("gas.alpha_in", "", "polytropic coefficient of charging", 1, 1.4,
      [](Scenario& s) -> double& { return s.axis.gas.alpha_in; });
  num("gas.alpha_out", "", "polytropic coefficient of discharging", 1, 1.4,
      [](Scenario& s) -> double& { return s.axis.gas.alpha_out; });
  num("gas.alpha", "", "polytropic coefficient of the volume change", 1, 1.4,
      [](Scenario& s) -> double& { return s.axis.gas.alpha; });

  // [valve]
  keys.push_back(choice_key<plant::ActuatorKind>(
      "valve.kind", "proportional 5/3 valve or four fast on/off 2/2 valves",
      {{"proportional", plant::ActuatorKind::proportional}, {"onoff", plant::ActuatorKind::onoff}},
      [](Scenario& s) -> plant::ActuatorKind& { return s.axis.valve.kind; }));
  keys.push_back(choice_key<plant::FlowModel>(
      "valve.flow_model", "ISO 6358 (C, b) or the thesis's nozzle (St Venant) form",
      {{"iso6358", plant::FlowModel::iso6358}, {"nozzle", plant::FlowModel::nozzle}},
      [](Scenario& s) -> plant::FlowModel& { return s.axis.valve.flow_model; }));
  keys.push_back(valve_size_key());  // before the conductance, which may override it
  num(
      "valve.sonic_conductance_m3_per_s_pa", "m^3/(s Pa)", "ISO 6358 C at full spool opening", 0,
      1e-6,
      [](Scenario& s) -> double& {
        return s.axis.valve.proportional.sonic_conductance_max_m3_per_s_pa;
      },
      true);
  num("valve.critical_ratio", "", "ISO 6358 critical pressure ratio b", 0, 0.999,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.critical_ratio; });
  num("valve.laminar_ratio", "", "pressure ratio above which flow is linearized", 0.9, 0.99999,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.laminar_ratio; });
  num("valve.natural_frequency_hz", "Hz", "spool dynamics natural frequency", 1, 1000,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.natural_frequency_hz; });
  num("valve.damping_ratio", "", "spool dynamics damping ratio", 0.05, 5,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.damping_ratio; });
  num("valve.overlap", "", "spool overlap (dead band) as a fraction of travel", 0, 0.5,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.overlap; });
  num("valve.leakage_conductance_m3_per_s_pa", "m^3/(s Pa)", "conductance of each path at centre",
      0, 1e-7, [](Scenario& s) -> double& {
        return s.axis.valve.proportional.leakage_conductance_m3_per_s_pa;
      });
  num(
      "valve.nozzle_discharge_coefficient", "", "mu of the nozzle form", 0, 1,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.nozzle_discharge_coefficient; },
      true);
  num("valve.nozzle_critical_ratio", "", "critical ratio of the nozzle form", 0.1, 0.9,
      [](Scenario& s) -> double& { return s.axis.valve.proportional.nozzle_critical_ratio; });
  num(
      "valve.onoff_sonic_conductance_m3_per_s_pa", "m^3/(s Pa)", "C of each on/off valve", 0, 1e-6,
      [](Scenario& s) -> double& { return s.axis.valve.onoff.sonic_conductance_m3_per_s_pa; },
      true);
  num("valve.onoff_critical_ratio", "", "b of each on/off valve", 0, 0.999,
      [](Scenario& s) -> double& { return s.axis.valve.onoff.critical_ratio; });
  num("valve.onoff_switching_delay_s", "s", "delay from command to the start of opening", 0, 0.1,
      [](Scenario& s) -> double& { return s.axis.valve.onoff.switching_delay_s; });
  num("valve.onoff_rise_time_s", "s", "opening / closing time after the delay", 0, 0.1,
      [](Scenario& s) -> double& { return s.axis.valve.onoff.rise_time_s; });

  // [friction]
  keys.push_back(choice_key<plant::FrictionModel>(
      "friction.model", "seal friction model",
      {{"lugre", plant::FrictionModel::lugre},
       {"karnopp", plant::FrictionModel::karnopp},
       {"none", plant::FrictionModel::none}},
      [](Scenario& s) -> plant::FrictionModel& { return s.axis.friction.model; }));
  num("friction.static_n", "N", "breakaway (static) friction F_s", 0, 1e4,
      [](Scenario& s) -> double& { return s.axis.friction.static_n; });
  num("friction.coulomb_n", "N", "Coulomb friction F_c", 0, 1e4,
      [](Scenario& s) -> double& { return s.axis.friction.coulomb_n; });
  num("friction.viscous_n_s_per_m", "N s/m", "viscous friction sigma_2", 0, 1e5,
      [](Scenario& s) -> double& { return s.axis.friction.viscous_n_s_per_m; });
  num(
      "friction.stribeck_m_per_s", "m/s", "Stribeck velocity v_s", 0, 10,
      [](Scenario& s) -> double& { return s.axis.friction.stribeck_m_per_s; }, true);
  num(
      "friction.bristle_stiffness_n_per_m", "N/m", "LuGre sigma_0", 0, 1e9,
      [](Scenario& s) -> double& { return s.axis.friction.bristle_stiffness_n_per_m; }, true);
  num("friction.bristle_damping_n_s_per_m", "N s/m", "LuGre sigma_1 (0 = 2*sqrt(sigma_0*M))", 0,
      1e6, [](Scenario& s) -> double& { return s.axis.friction.bristle_damping_n_s_per_m; });
  num(
      "friction.karnopp_stick_band_m_per_s", "m/s", "Karnopp zero-velocity band", 0, 0.1,
      [](Scenario& s) -> double& { return s.axis.friction.karnopp_stick_band_m_per_s; }, true);

  // After the friction keys (keys apply in table order): a twin whose seals rub more or less
  // than the preset the unit was set up for. Reads back as 1: the scaled forces are what the
  // keys above then show.
  KeySpec friction_scale =
      number_key("friction.scale", "-",
                 "multiplies friction.static_n, coulomb_n and viscous_n_s_per_m", 0, 100, nullptr);
  friction_scale.apply = [](Scenario& s, const KeyValue& v) {
    s.axis.friction.static_n *= v.number;
    s.axis.friction.coulomb_n *= v.number;
    s.axis.friction.viscous_n_s_per_m *= v.number;
  };
  friction_scale.read = [](const Scenario&) -> nlohmann::json { return 1.0; };
  keys.push_back(std::move(friction_scale));

  // [integrator]
  keys.push_back(choice_key<plant::IntegratorMode>(
      "integrator.mode", "fast fixed-step or accurate adaptive reference integration",
      {{"fast", plant::IntegratorMode::fast}, {"reference", plant::IntegratorMode::reference}},
      [](Scenario& s) -> plant::IntegratorMode& { return s.axis.integrator.mode; }));
  num(
      "integrator.fast_step_s", "s", "step of the fast mode", 0, 1e-3,
      [](Scenario& s) -> double& { return s.axis.integrator.fast_step_s; }, true);
  keys.push_back(choice_key<LongStepsChoice>(
      "integrator.long_steps",
      "fast mode: try each tick in long steps checked by an error estimate; auto: in open "
      "loop only (docs/twin.md)",
      {{"auto", LongStepsChoice::automatic},
       {"true", LongStepsChoice::on},
       {"false", LongStepsChoice::off}},
      [](Scenario& s) -> LongStepsChoice& { return s.long_steps; }));
  num("integrator.reference_tolerance", "", "relative tolerance of the reference mode", 1e-14, 1e-3,
      [](Scenario& s) -> double& { return s.axis.integrator.reference_tolerance; });

  // [sensor]
  keys.push_back(choice_key<plant::PositionSensorKind>(
      "sensor.kind", "position transducer",
      {{"incremental", plant::PositionSensorKind::incremental},
       {"absolute_ssi", plant::PositionSensorKind::absolute_ssi},
       {"fine_incremental", plant::PositionSensorKind::fine_incremental}},
      [](Scenario& s) -> plant::PositionSensorKind& { return s.axis.sensor.kind; }));
  num(
      "sensor.incremental_resolution_m", "m", "incremental encoder count", 0, 1e-3,
      [](Scenario& s) -> double& { return s.axis.sensor.incremental_resolution_m; }, true);
  num(
      "sensor.absolute_resolution_m", "m", "absolute transducer LSB", 0, 1e-3,
      [](Scenario& s) -> double& { return s.axis.sensor.absolute_resolution_m; }, true);
  num("sensor.absolute_latency_s", "s", "age of the SSI reading when it is clocked out", 0, 0.01,
      [](Scenario& s) -> double& { return s.axis.sensor.absolute_latency_s; });
  num(
      "sensor.fine_resolution_m", "m", "fine interpolated encoder count", 0, 1e-3,
      [](Scenario& s) -> double& { return s.axis.sensor.fine_resolution_m; }, true);
  num("sensor.position_noise_m", "m", "RMS position noise before quantization", 0, 1e-3,
      [](Scenario& s) -> double& { return s.axis.sensor.position_noise_m; });
  keys.push_back(bool_key("sensor.pressure_sensors", "chamber pressure sensors fitted",
                          [](Scenario& s) -> bool& { return s.axis.sensor.has_pressure_sensors; }));
  num("sensor.pressure_noise_pa", "Pa", "RMS pressure sensor noise", 0, 1e5,
      [](Scenario& s) -> double& { return s.axis.sensor.pressure_noise_pa; });

  // Keys that only some models read (plant/friction.hpp, chamber.cpp, onoff_valves.cpp,
  // position_sensor.cpp): set with another model they are refused, not dropped.
  only_with(keys, "friction.model", {"lugre", "karnopp"},
            {"friction.static_n", "friction.coulomb_n", "friction.viscous_n_s_per_m",
             "friction.stribeck_m_per_s", "friction.scale"});
  only_with(keys, "friction.model", {"lugre"},
            {"friction.bristle_stiffness_n_per_m", "friction.bristle_damping_n_s_per_m"});
  only_with(keys, "friction.model", {"karnopp"}, {"friction.karnopp_stick_band_m_per_s"});
  only_with(keys, "gas.model", {"polytropic"}, {"gas.alpha_in", "gas.alpha_out", "gas.alpha"});
  only_with(keys, "valve.kind", {"onoff"},
            {"valve.onoff_sonic_conductance_m3_per_s_pa", "valve.onoff_critical_ratio",
             "valve.onoff_switching_delay_s", "valve.onoff_rise_time_s"});
  only_with(keys, "sensor.kind", {"incremental"}, {"sensor.incremental_resolution_m"});
  only_with(keys, "sensor.kind", {"absolute_ssi"},
            {"sensor.absolute_resolution_m", "sensor.absolute_latency_s"});
  only_with(keys, "sensor.kind", {"fine_incremental"}, {"sensor.fine_resolution_m"});
  only_with(keys, "sensor.pressure_sensors", {"true"}, {"sensor.pressure_noise_pa"});
}

}  // namespace servopneu::sim
