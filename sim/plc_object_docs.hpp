#pragma once
// The sections of `servopneu objects` (sim/object_docs.hpp) for the PLC interface: the PLC
// objects (holding plc block), the input objects (status, health, signals, fault history)
// and the error codes, each walked from its dictionary in firmware/unit/.
#include <iosfwd>

namespace servopneu::sim {

void write_plc_objects(std::ostream& out, bool markdown);
void write_input_objects(std::ostream& out, bool markdown);
void write_error_codes(std::ostream& out, bool markdown);

}  // namespace servopneu::sim
