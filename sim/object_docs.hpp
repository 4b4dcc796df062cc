#pragma once
// The reference of the unit's object dictionary as text: `servopneu objects [--markdown]`
// prints it, and docs/plc.md holds each section's Markdown between its markers
// (`<!-- objects:ID begin -->` ... `<!-- objects:ID end -->`), which a test compares, so the
// page cannot drift from the code. A new kind of object adds one ObjectSection to
// object_sections().
#include <iosfwd>
#include <string>
#include <vector>

#include "firmware/dictionary/object.hpp"

namespace servopneu::sim {

struct ObjectSection {
  const char* id;     // the marker's name in docs/plc.md
  const char* title;  // the heading of the plain-text listing
  void (*write)(std::ostream& out, bool markdown);
};

// Every section, in the order `servopneu objects` prints them.
const std::vector<ObjectSection>& object_sections();

// A value as the dictionary writes it (the tables, errors that name an object): integers
// exactly, floats with the 7 digits a float32 holds.
std::string object_value_text(double value, fw::dictionary::ObjectType type);

// Lists `objects` grouped by their address block (firmware/dictionary/address_blocks.hpp):
// address, name, type, unit, access, range, default and doc. Shared by the sections.
void write_object_table(std::ostream& out, const std::vector<fw::dictionary::ObjectInfo>& objects,
                        bool markdown);

// A section's Markdown with its markers around it, as docs/plc.md holds it.
std::string marked_markdown(const ObjectSection& section);
std::string begin_marker(const ObjectSection& section);
std::string end_marker(const ObjectSection& section);

}  // namespace servopneu::sim
