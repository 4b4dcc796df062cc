#include "sim/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <toml++/toml.h>

#include "firmware/unit/axis_io.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/scenario_table.hpp"
#include "sim/toml_file.hpp"

namespace servopneu::sim {

namespace {

// A key's value and where it was written, applied after the whole input is read so that
// keys take effect in table order (the preset before what it presets), not file order.
struct Pending {
  KeyValue value;
  std::string where;
};

std::string describe(const toml::node& node) {
  std::ostringstream out;
  if (const auto* s = node.as_string()) {
    out << '"' << s->get() << '"';
  } else {
    node.visit([&out](const auto& concrete) { out << concrete; });
  }
  std::string text = out.str();
  return text.size() > 60 ? text.substr(0, 57) + "..." : text;
}

std::string where_in_file(const std::string& file, const toml::node& node) {
  // A table built in memory (a Python dict) has no lines: the key names the place.
  const auto& src = node.source();
  return src.begin.line == 0 ? file : file + ":" + std::to_string(src.begin.line);
}

[[noreturn]] void fail(const std::string& where, const KeySpec& key, const std::string& shown,
                       const std::string& problem) {
  throw ScenarioError(where + ": " + key.path + " = " + shown + ": " + problem +
                      "; allowed: " + key.allowed());
}

void check_range(const std::string& where, const KeySpec& key, const std::string& shown, double x) {
  if (!std::isfinite(x)) fail(where, key, shown, "not a finite number");
  const bool below = key.min_exclusive ? x <= key.min : x < key.min;
  if (below || x > key.max) fail(where, key, shown, "out of range");
}

std::optional<double> as_number(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

KeyValue convert(const KeySpec& key, const toml::node& node, const std::string& where) {
  const std::string shown = describe(node);
  KeyValue v;
  switch (key.type) {
    case KeyType::number: {
      const auto x = as_number(node);
      if (!x) fail(where, key, shown, "wrong type");
      check_range(where, key, shown, *x);
      v.number = *x;
      break;
    }
    case KeyType::integer: {
      const auto* i = node.as_integer();
      if (!i) fail(where, key, shown, "wrong type");
      check_range(where, key, shown, static_cast<double>(i->get()));
      v.integer = i->get();
      break;
    }
    case KeyType::boolean: {
      const auto* b = node.as_boolean();
      if (!b) fail(where, key, shown, "wrong type");
      v.boolean = b->get();
      break;
    }
    case KeyType::choice: {
      // A choice that includes "true" and "false" (integrator.long_steps: auto, true,
      // false) also takes TOML's booleans, so `long_steps = true` reads as before.
      const auto* b = node.as_boolean();
      const auto* s = node.as_string();
      if (!s && !b) fail(where, key, shown, "wrong type");
      v.text = s ? s->get() : (b->get() ? "true" : "false");
      if (std::find(key.choices.begin(), key.choices.end(), v.text) == key.choices.end())
        fail(where, key, shown, "unknown choice");
      break;
    }
    case KeyType::points: {
      const auto* array = node.as_array();
      if (!array) fail(where, key, shown, "wrong type");
      double previous_t = 0;
      for (const auto& element : *array) {
        const auto* pair = element.as_array();
        if (!pair || pair->size() != 2) fail(where, key, shown, "each point must be [t_s, value]");
        const auto t = as_number(*pair->get(0));
        const auto y = as_number(*pair->get(1));
        if (!t || !y) fail(where, key, shown, "each point must be two numbers");
        if (!std::isfinite(*t) || *t < previous_t)
          fail(where, key, shown, "times must be finite, >= 0 and not decreasing");
        check_range(where, key, shown, *y);
        previous_t = *t;
        v.points.emplace_back(*t, *y);
      }
      break;
    }
    case KeyType::number_list: {
      const auto* array = node.as_array();
      if (!array) fail(where, key, shown, "wrong type");
      for (const auto& element : *array) {
        const auto x = as_number(element);
        if (!x) fail(where, key, shown, "every element must be a number");
        check_range(where, key, shown, *x);
        v.numbers.push_back(*x);
      }
      if (v.numbers.empty()) fail(where, key, shown, "the list is empty");
      break;
    }
  }
  return v;
}

[[noreturn]] void unknown_key(const std::string& where, const std::string& path) {
  std::string message = where + ": unknown key '" + path + "'";
  const auto hints = closest_scenario_keys(path);
  if (!hints.empty()) {
    message += "; did you mean";
    for (std::size_t i = 0; i < hints.size(); ++i) message += (i ? ", " : " ") + hints[i];
  }
  throw ScenarioError(message + " (servopneu keys lists them all)");
}

// Dotted keys and sub-tables ([controller] smc.pulse.enabled = 0) flatten to
// one path, "controller.smc.pulse.enabled".
void collect_table(const std::string& file, const std::string& prefix, const toml::table& table,
                   std::map<std::string, Pending>& out) {
  for (const auto& [name, value] : table) {
    const std::string path = prefix + "." + std::string(name.str());
    if (const auto* sub = value.as_table()) {
      collect_table(file, path, *sub, out);
      continue;
    }
    const std::string where = where_in_file(file, value);
    const KeySpec* key = find_scenario_key(path);
    if (!key) unknown_key(where, path);
    out[path] = Pending{convert(*key, value, where), where};
  }
}

void collect(const std::string& file, const toml::table& root,
             std::map<std::string, Pending>& out) {
  for (const auto& [section, node] : root) {
    const auto* table = node.as_table();
    if (!table) {
      throw ScenarioError(where_in_file(file, node) + ": '" + std::string(section.str()) +
                          "' must be a section such as [axis], not a plain key");
    }
    collect_table(file, std::string(section.str()), *table, out);
  }
}

void collect_override(const std::string& text, std::map<std::string, Pending>& out) {
  const std::string where = "--set " + text;
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(where + ": expected section.key=value");
  const std::string path = text.substr(0, eq);
  std::string value_text = text.substr(eq + 1);
  const KeySpec* key = find_scenario_key(path);
  if (!key) unknown_key(where, path);
  // Choices may be given bare (--set sensor.kind=absolute_ssi); everything else is TOML.
  if (key->type == KeyType::choice && value_text.find('"') == std::string::npos)
    value_text = "\"" + value_text + "\"";
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value_text);
  } catch (const toml::parse_error&) {
    throw ScenarioError(where + ": '" + text.substr(eq + 1) +
                        "' is not a value; allowed: " + key->allowed());
  }
  out[path] = Pending{convert(*key, *parsed.get("v"), where), where};
}

void check_consistency(const Scenario& s, const std::map<std::string, Pending>& given) {
  auto where = [&](const std::string& path) {
    const auto it = given.find(path);
    return it != given.end() ? it->second.where : s.source + " (preset " + s.axis.preset + ")";
  };
  const auto& c = s.axis.cylinder;
  if (c.kind == plant::CylinderKind::single_rod && c.rod_m >= c.bore_m)
    throw ScenarioError(where("cylinder.rod_m") +
                        ": cylinder.rod_m must be smaller than "
                        "cylinder.bore_m for a single-rod cylinder");
  if (s.input.start_position_m > c.stroke_m)
    throw ScenarioError(where("input.start_position_mm") +
                        ": input.start_position_mm must lie within the stroke (0 to " +
                        std::to_string(c.stroke_m * 1e3) + " mm)");
  if (s.axis.friction.coulomb_n > s.axis.friction.static_n)
    throw ScenarioError(where("friction.coulomb_n") +
                        ": friction.coulomb_n must not exceed friction.static_n");
  const auto& v = s.axis.valve.proportional;
  if (v.critical_ratio >= v.laminar_ratio)
    throw ScenarioError(where("valve.critical_ratio") +
                        ": valve.critical_ratio must be below valve.laminar_ratio");
  const std::pair<const char*, double> demand_positions[] = {{"demand.from_mm", s.demand.from_m},
                                                             {"demand.to_mm", s.demand.to_m}};
  for (const auto& [key, x_m] : demand_positions) {
    if (x_m > c.stroke_m)
      throw ScenarioError(where(key) + ": " + key + " must lie within the stroke (0 to " +
                          std::to_string(c.stroke_m * 1e3) + " mm)");
  }
  // The unit decodes counts with its sensor's fixed resolution (firmware/unit/axis_io.hpp);
  // a closed loop whose twin quantizes differently would misread every position.
  if (s.closed_loop) {
    struct SensorKey {
      plant::PositionSensorKind kind;
      fw::PositionSensorKind firmware_kind;
      const char* key;
      double resolution_m;
    };
    const SensorKey sensors[] = {
        {plant::PositionSensorKind::incremental, fw::PositionSensorKind::incremental,
         "sensor.incremental_resolution_m", s.axis.sensor.incremental_resolution_m},
        {plant::PositionSensorKind::absolute_ssi, fw::PositionSensorKind::absolute_ssi,
         "sensor.absolute_resolution_m", s.axis.sensor.absolute_resolution_m},
        {plant::PositionSensorKind::fine_incremental, fw::PositionSensorKind::fine_incremental,
         "sensor.fine_resolution_m", s.axis.sensor.fine_resolution_m}};
    for (const auto& sensor : sensors) {
      if (sensor.kind != s.axis.sensor.kind) continue;
      const double unit_m =
          static_cast<double>(fw::unit::resolution_nm_x32(sensor.firmware_kind)) / 32.0 * 1e-9;
      if (std::abs(sensor.resolution_m - unit_m) > 1e-9 * unit_m)
        throw ScenarioError(where(sensor.key) + ": " + sensor.key +
                            " must be the positioning unit's " + std::to_string(unit_m) +
                            " m per count in a closed-loop run (the unit decodes that sensor "
                            "with its fixed resolution)");
    }
  }
  if (s.run.period_s > s.run.duration_s)
    throw ScenarioError(where("run.period_s") + ": run.period_s must not exceed the duration");
  if (s.axis.integrator.fast_step_s > s.run.period_s)
    throw ScenarioError(where("integrator.fast_step_s") +
                        ": integrator.fast_step_s must not exceed run.period_s");
}

// Unit settings that follow the axis unless the scenario sets them: the software limits
// keep 0.5 mm off each end stop, the SSI plausibility range is the stroke.
void derive_axis_dependent_defaults(Scenario& s, const std::map<std::string, Pending>& given) {
  constexpr double kEndMarginM = 0.5e-3;
  auto& unit = s.controller.unit;
  const double stroke_m = s.axis.cylinder.stroke_m;
  if (!given.contains("controller.soft_limit_min"))
    unit.unit.soft_limit_min_nm = static_cast<std::int32_t>(std::llround(kEndMarginM * 1e9));
  if (!given.contains("controller.soft_limit_max"))
    unit.unit.soft_limit_max_nm =
        static_cast<std::int32_t>(std::llround((stroke_m - kEndMarginM) * 1e9));
  if (!given.contains("controller.ssi_max_count"))
    unit.ssi.max_count = static_cast<std::int32_t>(
        std::min(std::ceil(stroke_m / s.axis.sensor.absolute_resolution_m), 16777215.0));
}

}  // namespace

Scenario scenario_from_table(const std::string& source, const toml::table& root,
                             const std::vector<std::string>& overrides) {
  std::map<std::string, Pending> given;
  collect(source, root, given);
  for (const auto& text : overrides) collect_override(text, given);

  Scenario scenario;
  scenario.source = source;
  // In the table's order (a preset before the keys it presets), the given keys only: their
  // places in the table, rather than a look-up in `given` for each of the table's keys.
  std::vector<std::pair<const KeySpec*, const KeyValue*>> in_table_order;
  in_table_order.reserve(given.size());
  for (const auto& [path, pending] : given)
    in_table_order.emplace_back(find_scenario_key(path), &pending.value);
  std::sort(in_table_order.begin(), in_table_order.end(),
            [](const auto& a, const auto& b) { return std::less<>()(a.first, b.first); });
  for (const auto& [key, value] : in_table_order) key->apply(scenario, *value);
  for (const auto& [key_path, pending] : given) {
    if (key_path.starts_with("controller.") || key_path.starts_with("demand."))
      scenario.closed_loop = true;
  }
  for (const auto& [path, pending] : given) {
    const std::string why = why_without_effect(*find_scenario_key(path), scenario);
    if (!why.empty()) throw ScenarioError(pending.where + ": " + path + " " + why);
  }
  derive_axis_dependent_defaults(scenario, given);
  check_consistency(scenario, given);
  scenario.axis.sensor.seed = scenario.run.seed;
  scenario.axis.integrator.long_steps = takes_long_steps(scenario, true);
  return scenario;
}

Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides) {
  const toml::table root = parse_toml_file(path, "scenario");
  return scenario_from_table(path, root, overrides);
}

Scenario default_closed_loop_scenario(const std::vector<std::string>& overrides) {
  Scenario scenario = scenario_from_table("(built-in defaults)", toml::table{}, overrides);
  scenario.closed_loop = true;
  return scenario;
}

bool takes_long_steps(const Scenario& scenario, bool controller_in_loop) {
  switch (scenario.long_steps) {
    case LongStepsChoice::on:
      return true;
    case LongStepsChoice::off:
      return false;
    case LongStepsChoice::automatic:
      break;
  }
  return !controller_in_loop;
}

double valve_volts_at(const OpenLoopInput& input, double t_s) {
  double volts = 5.0;
  for (const auto& [t, v] : input.valve_volts) {
    if (t > t_s) break;
    volts = v;
  }
  return volts;
}

}  // namespace servopneu::sim
