#include "sim/scenario_keys.hpp"

#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

#include "sim/prefault.hpp"

namespace servopneu::sim {

namespace {

std::string format_number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string KeySpec::allowed() const {
  const std::string unit_suffix = unit.empty() ? "" : " " + unit;
  auto range = [&] {
    const bool has_min = min > -std::numeric_limits<double>::infinity();
    const bool has_max = max < std::numeric_limits<double>::infinity();
    if (has_min && has_max)
      return std::string(min_exclusive ? " in (" : " in [") + format_number(min) + ", " +
             format_number(max) + "]" + unit_suffix;
    if (has_min) return (min_exclusive ? " > " : " >= ") + format_number(min) + unit_suffix;
    if (has_max) return " <= " + format_number(max) + unit_suffix;
    return unit_suffix.empty() ? std::string() : " (" + unit + ")";
  };
  switch (type) {
    case KeyType::number:
      return "a number" + range();
    case KeyType::integer:
      return "an integer" + range();
    case KeyType::boolean:
      return "true or false";
    case KeyType::choice: {
      std::string list;
      for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
      return "one of " + list;
    }
    case KeyType::points:
      return "an array of [t_s, value] pairs with t_s >= 0 and rising, values" + range();
    case KeyType::number_list:
      return "an array of numbers" + range();
  }
  return {};
}

namespace {

std::string alternatives(const std::vector<std::string>& values) {
  std::string out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i) out += i + 1 == values.size() ? " or " : ", ";
    out += values[i];
  }
  return out;
}

// A selector's effective value as its choices spell it ("none", "true").
std::string selector_text(const KeySpec& selector, const Scenario& scenario) {
  const nlohmann::json value = selector.read(scenario);
  return value.is_string() ? value.get<std::string>() : value.dump();
}

}  // namespace

std::string KeySpec::acts_when() const {
  if (selector.empty()) return {};
  return "only with " + selector + " = " + alternatives(selector_values);
}

std::string why_without_effect(const KeySpec& key, const Scenario& scenario) {
  if (key.selector.empty()) return {};
  const KeySpec* selector = find_scenario_key(key.selector);
  if (!selector) return {};
  const std::string value = selector_text(*selector, scenario);
  for (const auto& v : key.selector_values)
    if (v == value) return {};
  const std::string shown = selector->type == KeyType::choice ? "\"" + value + "\"" : value;
  return "has no effect with " + key.selector + " = " + shown + " (it acts " + key.acts_when() +
         "); remove it or set " + key.selector;
}

void only_with(std::vector<KeySpec>& keys, const std::string& selector,
               const std::vector<std::string>& values, const std::vector<std::string>& paths) {
  for (const auto& path : paths) {
    const auto it =
        std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.path == path; });
    // A misspelt path here is a bug of the key table, caught by the first test that loads it.
    if (it == keys.end()) throw std::logic_error("only_with: no key " + path);
    it->selector = selector;
    it->selector_values = values;
  }
}

KeySpec number_key(std::string path, std::string unit, std::string help, double min, double max,
                   NumberRef ref, bool min_exclusive) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::number;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = min;
  k.max = max;
  k.min_exclusive = min_exclusive;
  k.apply = [ref](Scenario& s, const KeyValue& v) { ref(s) = v.number; };
  k.read = [ref](const Scenario& s) -> nlohmann::json { return ref(const_cast<Scenario&>(s)); };
  return k;
}

KeySpec integer_key(std::string path, std::string help, double min, double max,
                    std::function<void(Scenario&, long long)> set,
                    std::function<long long(const Scenario&)> get) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::integer;
  k.help = std::move(help);
  k.min = min;
  k.max = max;
  k.apply = [set](Scenario& s, const KeyValue& v) { set(s, v.integer); };
  k.read = [get](const Scenario& s) -> nlohmann::json { return get(s); };
  return k;
}

KeySpec bool_key(std::string path, std::string help, std::function<bool&(Scenario&)> ref) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::boolean;
  k.help = std::move(help);
  k.apply = [ref](Scenario& s, const KeyValue& v) { ref(s) = v.boolean; };
  k.read = [ref](const Scenario& s) -> nlohmann::json { return ref(const_cast<Scenario&>(s)); };
  return k;
}

KeySpec points_key(std::string path, std::string unit, std::string help, double min, double max,
                   PointsRef ref, double scale) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::points;
  k.unit = std::move(unit);
  k.help = std::move(help);
  k.min = min;
  k.max = max;
  k.apply = [ref, scale](Scenario& s, const KeyValue& v) {
    auto& points = ref(s);
    points.clear();
    for (const auto& [t, y] : v.points) points.emplace_back(t, y * scale);
  };
  k.read = [ref, scale](const Scenario& s) -> nlohmann::json {
    nlohmann::json points = nlohmann::json::array();
    for (const auto& [t, y] : ref(const_cast<Scenario&>(s))) points.push_back({t, y / scale});
    return points;
  };
  return k;
}

const std::vector<KeySpec>& scenario_keys() {
  static const std::vector<KeySpec> keys = [] {
    std::vector<KeySpec> all;
    // Some 1100 keys: reserved so that building the table, part of every command's start-up,
    // never moves them to a larger buffer. Not shrunk afterwards: that moved every key once
    // more into a second buffer (page faults and copies at every start-up), while the
    // unused tail of this one is never touched and so costs no memory.
    all.reserve(2048);
    prefault_for_writing(all.data(), 1200 * sizeof(KeySpec));
    add_plant_keys(all);
    add_run_keys(all);
    add_controller_keys(all);
    add_fault_keys(all);
    return all;
  }();
  return keys;
}

const KeySpec* find_scenario_key(const std::string& path) {
  // Every key of a file, every --set and every grid point's override is looked up here: an
  // index beside the table rather than a walk through its some 1100 paths (the first key of
  // a path wins, as the walk found it).
  static const std::unordered_map<std::string_view, const KeySpec*> index = [] {
    std::unordered_map<std::string_view, const KeySpec*> paths;
    paths.reserve(2 * scenario_keys().size());
    for (const auto& k : scenario_keys()) paths.emplace(k.path, &k);
    return paths;
  }();
  const auto it = index.find(path);
  return it == index.end() ? nullptr : it->second;
}

std::vector<std::string> closest_scenario_keys(const std::string& path, std::size_t count) {
  std::vector<std::pair<std::size_t, std::string>> ranked;
  for (const auto& k : scenario_keys()) ranked.emplace_back(edit_distance(path, k.path), k.path);
  std::sort(ranked.begin(), ranked.end());
  std::vector<std::string> best;
  for (std::size_t i = 0; i < ranked.size() && best.size() < count; ++i)
    if (ranked[i].first <= std::max<std::size_t>(3, path.size() / 3))
      best.push_back(ranked[i].second);
  return best;
}

nlohmann::json scenario_to_json(const Scenario& scenario) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& k : scenario_keys()) {
    // Grouped by section only; deeper dots stay in the key ("smc.pulse.enabled").
    const auto dot = k.path.find('.');
    out[k.path.substr(0, dot)][k.path.substr(dot + 1)] = k.read(scenario);
  }
  return out;
}

}  // namespace servopneu::sim
