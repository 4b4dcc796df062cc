#pragma once
// The parameter set as a file: a backup the page downloads and restores
// (docs/operating-window.md "Backup and restore"). JSON, one entry per parameter object
// with its name, address, unit and value in the object's register unit:
//   {"format": "servopneu.parameters", "format_version": 1, "parameter_layout": 3,
//    "objects": [{"name": "soft_limit_min", "address": 1004, "unit": "nm", "value": 500000}, ...]}
#include <string>
#include <utility>
#include <vector>

#include "io/web/unit_link.hpp"

namespace servopneu::io::web {

std::string backup_text(const std::vector<ParameterValue>& rows);

struct RestoreSet {
  std::vector<std::pair<std::string, double>> values;  // name, value
  std::vector<std::string> problems;                   // each naming its entry
};

// Reads a backup: the format, and each entry's shape, address and unit against the
// dictionary. Ranges and the rules across rows are the unit link's to check.
RestoreSet parse_backup(const std::string& text);

}  // namespace servopneu::io::web
