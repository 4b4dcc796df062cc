#pragma once
// A scenario as Python holds it: the checked sim::Scenario and the keys it was given, as a
// table of sections with dotted keys ({"controller": {"law": "pid", "pid.kp": 3.0}}), the
// overrides already merged in. That table is what to_dict(), to_toml() and pickling hand
// on; reading it back runs the loader's checks again and gives the same scenario.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/scenario.hpp"

namespace servopneu::python {

struct PyScenario {
  std::string source;  // the file, or "<dict>", as messages name it
  toml::table keys;    // [section] dotted.key = value, every key the scenario sets
  sim::Scenario scenario;

  // The loader's path: `root` as read (a file's table or a dict's), then the overrides
  // ("section.key=value", TOML value text) as --set applies them. Throws ScenarioError.
  static PyScenario load(const std::string& source, const toml::table& root,
                         const std::vector<std::string>& overrides);

  std::string to_toml() const;
};

}  // namespace servopneu::python
