// Scenario keys of a closed-loop run: [controller] (the unit's law, estimator and every
// parameter of its parameter table, the one the PLC registers use) and [demand] (what the
// virtual PLC asks for).
#include <cstring>

#include "firmware/estimation/estimator.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

namespace {

// Objects that scenarios spell as names or take from another section: the law and the
// sliding mode configuration are controller.law ("smc_fig9_10"), the sensor is
// sensor.kind, the estimator controller.estimator, the demand's shape demand.kind.
bool spelled_elsewhere(const char* name) {
  for (const char* other :
       {"sensor_kind", "estimator_kind", "demand_kind", "law_kind", "smc.configuration"})
    if (std::strcmp(name, other) == 0) return true;
  return false;
}

KeySpec parameter_key(const fw::unit::ParamDescriptor<UnitParameters>& row) {
  KeySpec k;
  k.path = std::string("controller.") + row.name;
  k.type = row.type == fw::unit::ParamType::i32 ? KeyType::integer : KeyType::number;
  k.unit = row.unit;
  k.help = std::string(row.doc) + " (holding " + std::to_string(row.address) + ", docs/plc.md)";
  k.min = row.min;
  k.max = row.max;
  const auto set = row.set;
  const auto get = row.get;
  const bool integer = row.type == fw::unit::ParamType::i32;
  k.apply = [set, integer](Scenario& s, const KeyValue& v) {
    set(s.controller.unit, integer ? static_cast<double>(v.integer) : v.number);
  };
  k.read = [get, integer](const Scenario& s) -> nlohmann::json {
    const double value = get(s.controller.unit);
    if (integer) return static_cast<long long>(value);
    return value;
  };
  return k;
}

// A key in mm (or ms) stored in SI.
KeySpec scaled_key(std::string path, std::string unit, std::string help, double min, double max,
                   double scale, std::function<double&(Scenario&)> ref,
                   bool min_exclusive = false) {
  KeySpec k = number_key(std::move(path), std::move(unit), std::move(help), min, max, nullptr,
                         min_exclusive);
  k.apply = [ref, scale](Scenario& s, const KeyValue& v) { ref(s) = v.number * scale; };
  k.read = [ref, scale](const Scenario& s) -> nlohmann::json {
    return ref(const_cast<Scenario&>(s)) / scale;
  };
  return k;
}

KeySpec estimator_key() {
  std::vector<std::pair<std::string, fw::estimation::EstimatorKind>> names;
  for (const auto kind : fw::estimation::kEstimatorKinds)
    names.emplace_back(fw::estimation::name(kind), kind);
  return choice_key<fw::estimation::EstimatorKind>(
      "controller.estimator", "velocity and acceleration estimator", names,
      [](Scenario& s) -> fw::estimation::EstimatorKind& {
        return s.controller.unit.estimator.kind;
      });
}

// controller.law names the law, and a sliding mode law by its thesis figure: choosing
// "smc_fig9_10" selects the smc law, its configuration and that configuration's preset,
// which the controller.smc.* keys of the scenario then override (keys apply in table order).
KeySpec law_key() {
  namespace c = fw::control;
  KeySpec k;
  k.path = "controller.law";
  k.type = KeyType::choice;
  k.help = "control law (docs/control.md); sliding mode laws by thesis figure";
  for (std::size_t i = 0; i < c::kLawChoiceCount; ++i)
    k.choices.push_back(c::choice_name(c::law_choice(i)));
  k.apply = [](Scenario& s, const KeyValue& v) {
    c::LawChoice choice;
    if (!c::law_from_name(v.text.c_str(), choice)) return;
    auto& unit = s.controller.unit;
    unit.law_kind = choice.kind;
    if (choice.kind == c::LawKind::smc) {
      unit.law.smc_configuration = choice.smc;
      unit.law.smc = c::smc_preset<float>(choice.smc);
    }
  };
  k.read = [](const Scenario& s) -> nlohmann::json {
    const auto& unit = s.controller.unit;
    return c::choice_name({unit.law_kind, unit.law.smc_configuration});
  };
  return k;
}

}  // namespace

void add_controller_keys(std::vector<KeySpec>& keys) {
  keys.push_back(law_key());
  keys.push_back(estimator_key());
  keys.push_back(
      scaled_key("controller.computation_delay_ms", "ms",
                 "time from sensor read to valve command within the period", 0, 2, 1e-3,
                 [](Scenario& s) -> double& { return s.controller.computation_delay_s; }));
  keys.push_back(scaled_key("controller.position_window_mm", "mm",
                            "target reached tolerance (0x6067)", 0, 100, 1e-3,
                            [](Scenario& s) -> double& { return s.controller.position_window_m; }));
  keys.push_back(
      scaled_key("controller.position_window_time_ms", "ms",
                 "exact stop: time inside the window before target reached (0x6068)", 0, 65535,
                 1e-3, [](Scenario& s) -> double& { return s.controller.position_window_time_s; }));
  keys.push_back(scaled_key(
      "controller.following_error_window_mm", "mm", "following error window, 0 = off (0x6065)", 0,
      1000, 1e-3, [](Scenario& s) -> double& { return s.controller.following_error_window_m; }));
  keys.push_back(scaled_key(
      "controller.following_error_timeout_ms", "ms", "following error timeout (0x6066)", 0, 65535,
      1e-3, [](Scenario& s) -> double& { return s.controller.following_error_timeout_s; }));
  keys.push_back(
      bool_key("controller.commission",
               "the virtual PLC first runs the unit's commissioning (mode -1), then the set-points "
               "(their times counted from its end) with the identified axis model",
               [](Scenario& s) -> bool& { return s.controller.commission; }));
  for (const auto& row : fw::unit::kParameterTable<float>)
    if (!spelled_elsewhere(row.name)) keys.push_back(parameter_key(row));

  keys.push_back(choice_key<DemandKind>("demand.kind", "what the virtual PLC commands",
                                        {{"step", DemandKind::step},
                                         {"trapezoid", DemandKind::trapezoid},
                                         {"jerk_limited", DemandKind::jerk_limited},
                                         {"sine", DemandKind::sine},
                                         {"sequence", DemandKind::sequence}},
                                        [](Scenario& s) -> DemandKind& { return s.demand.kind; }));
  keys.push_back(scaled_key("demand.from_mm", "mm", "start position, piston at rest", 0, 5000, 1e-3,
                            [](Scenario& s) -> double& { return s.demand.from_m; }));
  keys.push_back(scaled_key("demand.to_mm", "mm", "target of the move", 0, 5000, 1e-3,
                            [](Scenario& s) -> double& { return s.demand.to_m; }));
  keys.push_back(number_key("demand.at_s", "s", "time the set-point is issued", 0, 3600,
                            [](Scenario& s) -> double& { return s.demand.at_s; }));
  keys.push_back(scaled_key("demand.velocity_mm_s", "mm/s", "profile velocity, 0 = unit maximum", 0,
                            5000, 1e-3,
                            [](Scenario& s) -> double& { return s.demand.velocity_m_s; }));
  keys.push_back(scaled_key("demand.acceleration_mm_s2", "mm/s^2",
                            "profile acceleration and deceleration, 0 = unit maximum", 0, 1e6, 1e-3,
                            [](Scenario& s) -> double& { return s.demand.acceleration_m_s2; }));
  keys.push_back(points_key(
      "demand.sequence", "mm", "set-points [t_s, position_mm] issued in turn (kind = sequence)", 0,
      5000,
      [](Scenario& s) -> std::vector<std::pair<double, double>>& { return s.demand.sequence_m; },
      1e-3));
  keys.push_back(scaled_key("metrics.band_mm", "mm",
                            "settling band, 0 = max(0.01 mm, one sensor count)", 0, 100, 1e-3,
                            [](Scenario& s) -> double& { return s.settling_band_m; }));
}

}  // namespace servopneu::sim
