#pragma once
// load_scenario on a TOML table already in memory: the Python binding's dicts and the
// scenarios a Dask worker receives as text go through the same checks and messages as a
// file. `source` names the table in messages (a path, or "<dict>").
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/scenario.hpp"

namespace servopneu::sim {

Scenario scenario_from_table(const std::string& source, const toml::table& root,
                             const std::vector<std::string>& overrides = {});

}  // namespace servopneu::sim
