#include "io/web/parameter_backup.hpp"

#include <nlohmann/json.hpp>

#include "firmware/unit/parameters/unit_parameters.hpp"

namespace servopneu::io::web {
namespace {

using json = nlohmann::json;
constexpr const char* kFormat = "servopneu.parameters";
constexpr int kFormatVersion = 1;

}  // namespace

std::string backup_text(const std::vector<ParameterValue>& rows) {
  json objects = json::array();
  for (const ParameterValue& p : rows) {
    objects.push_back({{"name", p.descriptor->name},
                       {"address", p.address},
                       {"unit", p.descriptor->unit},
                       {"value", p.value}});
  }
  const json file = {{"format", kFormat},
                     {"format_version", kFormatVersion},
                     {"parameter_layout", fw::unit::kParameterLayoutVersion},
                     {"objects", objects}};
  return file.dump(1) + "\n";
}

RestoreSet parse_backup(const std::string& text) {
  RestoreSet out;
  const json file = json::parse(text, nullptr, false);
  if (!file.is_object() || file.value("format", "") != kFormat) {
    out.problems.push_back(std::string("not a parameter backup: expected a JSON object with "
                                       "\"format\": \"") +
                           kFormat + "\" (GET /api/parameters/backup writes one)");
    return out;
  }
  if (!file.contains("format_version") || file["format_version"] != kFormatVersion) {
    out.problems.push_back(
        "format_version " +
        (file.contains("format_version") ? file["format_version"].dump() : std::string("missing")) +
        " refused: this unit reads version " + std::to_string(kFormatVersion));
    return out;
  }
  if (!file.contains("objects") || !file["objects"].is_array() || file["objects"].empty()) {
    out.problems.push_back(
        "\"objects\": expected a non-empty array of {name, address, unit, value}");
    return out;
  }
  std::size_t index = 0;
  for (const json& entry : file["objects"]) {
    const std::string at = "objects[" + std::to_string(index++) + "]";
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string()) {
      out.problems.push_back(at + ": expected {\"name\": text, \"address\", \"unit\", \"value\"}");
      continue;
    }
    const std::string name = entry["name"];
    const std::string what = at + " '" + name + "'";
    if (!entry.contains("value") || !entry["value"].is_number()) {
      out.problems.push_back(what + ": \"value\" must be a number");
      continue;
    }
    // Names are the key; the address, when given, must be the dictionary's, so a file of
    // another layout is refused rather than read into the wrong object. (The unit is for
    // the reader: an enumeration's unit text grows with its values.)
    if (const auto* d = fw::unit::parameter_named(name.c_str())) {
      if (entry.contains("address") &&
          (!entry["address"].is_number_integer() || entry["address"] != d->address)) {
        out.problems.push_back(what + ": address " + entry["address"].dump() +
                               " in the file, but the unit holds it at " +
                               std::to_string(d->address));
        continue;
      }
    }
    out.values.emplace_back(name, entry["value"].get<double>());
  }
  return out;
}

}  // namespace servopneu::io::web
