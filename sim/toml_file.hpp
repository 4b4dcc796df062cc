#pragma once
// Reading a TOML file with the project's error form: "path: cannot read the <what> file"
// or "path:line:column: TOML syntax error: ...", as a ScenarioError.
#include <string>

#include <toml++/toml.h>

namespace servopneu::sim {

toml::table parse_toml_file(const std::string& path, const char* what);

}  // namespace servopneu::sim
