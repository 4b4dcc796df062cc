#include "sim/toml_file.hpp"

#include <filesystem>

#include "sim/scenario_error.hpp"

namespace servopneu::sim {

toml::table parse_toml_file(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path + ": cannot read the " + what + " file (no such file)");
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                        std::to_string(e.source().begin.column) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
}

}  // namespace servopneu::sim
