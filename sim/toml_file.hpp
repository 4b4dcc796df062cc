#pragma once
// Reading a TOML file with the project's error form: "path: cannot read the <what> file"
// or "path:line:column: TOML syntax error: ...", as a ScenarioError.
//
// toml++ parses nested tables and arrays by recursion and keeps every node in memory, so
// a small file nested thousands of levels deep overflows the stack and a huge array
// exhausts memory. The file is therefore checked against the limits below before it is
// parsed; scenario and grid files are a few kilobytes and a few levels deep.
#include <cstddef>
#include <string>

#include <toml++/toml.h>

namespace servopneu::sim {

inline constexpr std::size_t kTomlMaxFileBytes = 1 << 20;
// Levels of tables, arrays and dotted key parts, counted together.
inline constexpr int kTomlMaxDepth = 32;
inline constexpr std::size_t kTomlMaxArrayElements = 65536;

toml::table parse_toml_file(const std::string& path, const char* what);
// The same checks and messages for text already in memory (a scenario shipped to a Dask
// worker, a pickled one); `source` names it in messages.
toml::table parse_toml_text(const std::string& text, const std::string& source, const char* what);

}  // namespace servopneu::sim
