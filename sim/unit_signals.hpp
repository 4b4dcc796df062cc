#pragma once
// The unit's columns of a closed-loop trace: the snapshot signals marked for the trace
// (fw::unit::kSignals, firmware/unit/unit_snapshot.hpp), in that list's order and under
// its names, so the trace, the registers and the page call a signal the same.
#include <string>
#include <vector>

#include "firmware/unit/unit_snapshot.hpp"

namespace servopneu::sim {

// Appends the names of the unit's trace columns.
void append_unit_signal_columns(std::vector<std::string>& columns);
// Appends this tick's values of those columns, in the same order.
void append_unit_signals(const fw::unit::UnitSnapshot<float>& snapshot, std::vector<double>& row);

}  // namespace servopneu::sim
