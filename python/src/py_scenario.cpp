#include "python/src/py_scenario.hpp"

#include <sstream>

#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/scenario_table.hpp"

namespace servopneu::python {

namespace {

// Copies `node` into table[key] whatever its concrete type.
void put(toml::table& table, const std::string& key, const toml::node& node) {
  node.visit([&](const auto& concrete) { table.insert_or_assign(key, concrete); });
}

// [controller] smc = { pulse.enabled = 1 } and [controller.smc.pulse] enabled = 1 both
// become controller["smc.pulse.enabled"]: one spelling per key, so a later value replaces
// an earlier one exactly as the loader's own key map does.
void flatten(const toml::table& table, const std::string& prefix, toml::table& out) {
  for (const auto& [name, value] : table) {
    const std::string path =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = value.as_table()) {
      flatten(*sub, path, out);
    } else {
      put(out, path, value);
    }
  }
}

// An override's value as the loader reads it (sim/scenario.cpp collect_override): TOML
// value text, a bare word for a choice.
void merge_override(const std::string& text, toml::table& keys) {
  const auto eq = text.find('=');
  const std::string path = text.substr(0, eq);
  std::string value_text = text.substr(eq + 1);
  const sim::KeySpec* key = sim::find_scenario_key(path);
  if (key && key->type == sim::KeyType::choice && value_text.find('"') == std::string::npos)
    value_text = "\"" + value_text + "\"";
  const toml::table parsed = toml::parse("v = " + value_text);
  const auto dot = path.find('.');
  const std::string section = path.substr(0, dot);
  if (!keys.contains(section)) keys.insert(section, toml::table{});
  put(*keys.get_as<toml::table>(section), path.substr(dot + 1), *parsed.get("v"));
}

}  // namespace

PyScenario PyScenario::load(const std::string& source, const toml::table& root,
                            const std::vector<std::string>& overrides) {
  PyScenario out;
  out.source = source;
  out.scenario = sim::scenario_from_table(source, root, overrides);
  // Only a table the loader accepted gets here: every section is a table.
  for (const auto& [section, node] : root) {
    toml::table flat;
    flatten(*node.as_table(), "", flat);
    out.keys.insert_or_assign(section.str(), std::move(flat));
  }
  for (const auto& text : overrides) merge_override(text, out.keys);
  return out;
}

std::string PyScenario::to_toml() const {
  std::ostringstream text;
  text << toml::toml_formatter(keys);
  return text.str() + "\n";
}

}  // namespace servopneu::python
