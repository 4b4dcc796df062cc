#include "sim/plc_object_docs.hpp"

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "firmware/unit/plc/input_registers.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "firmware/unit/supervision/error_code.hpp"
#include "sim/object_docs.hpp"

namespace servopneu::sim {

namespace dict = fw::dictionary;

namespace {
// A Markdown table cell: a '|' (as in |y_d - y|) would end the cell, even in a code span.
std::string cell(const char* text) {
  std::string out;
  for (const char* c = text; *c != '\0'; ++c) {
    if (*c == '|') out += '\\';
    out += *c;
  }
  return out;
}
}  // namespace

void write_plc_objects(std::ostream& out, bool markdown) {
  std::vector<dict::ObjectInfo> objects;
  for (const auto& row : fw::unit::kPlcObjects) objects.push_back(row.object);
  write_object_table(out, objects, markdown);
}

void write_input_objects(std::ostream& out, bool markdown) {
  std::vector<dict::ObjectInfo> objects;
  fw::unit::detail::for_each_input_object<float>(
      [&](const dict::ObjectInfo& o) { objects.push_back(o); });
  // The signal list is in trace order; the tables go by address.
  std::stable_sort(objects.begin(), objects.end(),
                   [](const auto& a, const auto& b) { return a.address < b.address; });
  write_object_table(out, objects, markdown);
}

void write_error_codes(std::ostream& out, bool markdown) {
  if (markdown) {
    out << "| error code | name | text | cause | reaction | reset |\n"
        << "|---|---|---|---|---|---|\n";
  }
  for (const auto& e : fw::unit::kErrorCodes) {
    char code[8];
    std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(e.code));
    if (markdown) {
      out << "| " << code << " | `" << e.name << "` | " << cell(e.text) << " | " << cell(e.cause)
          << " | " << fw::unit::reaction_name(e.reaction) << " | " << cell(e.reset) << " |\n";
    } else {
      out << "  " << code << "  " << e.name << "  " << e.text << "\n      cause: " << e.cause
          << "\n      reaction: " << fw::unit::reaction_name(e.reaction) << "; reset: " << e.reset
          << "\n";
    }
  }
}

}  // namespace servopneu::sim
