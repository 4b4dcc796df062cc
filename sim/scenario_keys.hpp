#pragma once
// The table of every scenario key: its path, type, unit, range and how it reads and
// writes a Scenario. One table serves the TOML loader, --set, the effective-parameter
// echo in summary.json and the printed key reference.
#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/scenario.hpp"

namespace servopneu::sim {

enum class KeyType { number, integer, boolean, choice, points, number_list };

// A value as read from TOML or --set, already checked against the key's type.
struct KeyValue {
  double number = 0;
  long long integer = 0;
  bool boolean = false;
  std::string text;
  std::vector<std::pair<double, double>> points;
  std::vector<double> numbers;
};

struct KeySpec {
  std::string path;  // "section.key"
  KeyType type = KeyType::number;
  std::string unit;
  std::string help;
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_exclusive = false;
  std::vector<std::string> choices;  // for KeyType::choice
  std::function<void(Scenario&, const KeyValue&)> apply;
  std::function<nlohmann::json(const Scenario&)> read;
  // A key that acts only while another key (its selector) has one of these values, e.g.
  // friction.stribeck_m_per_s only with friction.model lugre or karnopp. Empty: always.
  // Setting it otherwise is refused: the model would drop it without a word.
  std::string selector;
  std::vector<std::string> selector_values;

  std::string allowed() const;    // "a number in [0, 50] kg", "one of lugre, karnopp, none"
  std::string acts_when() const;  // "only with friction.model = lugre or karnopp", or ""
};

const std::vector<KeySpec>& scenario_keys();
const KeySpec* find_scenario_key(const std::string& path);
// The known keys closest to a misspelt one, for "did you mean" hints.
std::vector<std::string> closest_scenario_keys(const std::string& path, std::size_t count = 3);

// Why `key`, when a scenario sets it, has no effect on `scenario` (its selector has another
// value); empty when it acts.
std::string why_without_effect(const KeySpec& key, const Scenario& scenario);
// Marks `paths` as acting only while `selector` has one of `values`.
void only_with(std::vector<KeySpec>& keys, const std::string& selector,
               const std::vector<std::string>& values, const std::vector<std::string>& paths);

// Effective values of every key, grouped by section.
nlohmann::json scenario_to_json(const Scenario& scenario);

// Registration helpers, used by each layer's key file.
using NumberRef = std::function<double&(Scenario&)>;
KeySpec number_key(std::string path, std::string unit, std::string help, double min, double max,
                   NumberRef ref, bool min_exclusive = false);
KeySpec integer_key(std::string path, std::string help, double min, double max,
                    std::function<void(Scenario&, long long)> set,
                    std::function<long long(const Scenario&)> get);
KeySpec bool_key(std::string path, std::string help, std::function<bool&(Scenario&)> ref);
// [t_s, value] points; the file's values are `scale` times the stored ones' inverse
// (scale 1e-3: the file says mm, the scenario keeps m).
using PointsRef = std::function<std::vector<std::pair<double, double>>&(Scenario&)>;
KeySpec points_key(std::string path, std::string unit, std::string help, double min, double max,
                   PointsRef ref, double scale = 1.0);

template <typename Enum>
KeySpec choice_key(std::string path, std::string help,
                   std::vector<std::pair<std::string, Enum>> names,
                   std::function<Enum&(Scenario&)> ref) {
  KeySpec k;
  k.path = std::move(path);
  k.type = KeyType::choice;
  k.help = std::move(help);
  for (const auto& [name, value] : names) k.choices.push_back(name);
  k.apply = [names, ref](Scenario& s, const KeyValue& v) {
    for (const auto& [name, value] : names)
      if (name == v.text) ref(s) = value;
  };
  k.read = [names, ref](const Scenario& s) -> nlohmann::json {
    const Enum current = ref(const_cast<Scenario&>(s));
    for (const auto& [name, value] : names)
      if (value == current) return name;
    return nullptr;
  };
  return k;
}

// Each layer contributes its keys.
void add_plant_keys(std::vector<KeySpec>& keys);
void add_run_keys(std::vector<KeySpec>& keys);
void add_controller_keys(std::vector<KeySpec>& keys);
void add_fault_keys(std::vector<KeySpec>& keys);

}  // namespace servopneu::sim
