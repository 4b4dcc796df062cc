#include "sim/unit_signals.hpp"

namespace servopneu::sim {

void append_unit_signal_columns(std::vector<std::string>& columns) {
  for (const auto& signal : fw::unit::kSignals<float>) {
    if (signal.views & fw::unit::signal_view::trace) columns.emplace_back(signal.object.name);
  }
}

void append_unit_signals(const fw::unit::UnitSnapshot<float>& snapshot, std::vector<double>& row) {
  for (const auto& signal : fw::unit::kSignals<float>) {
    if (signal.views & fw::unit::signal_view::trace) row.push_back(signal.get(snapshot));
  }
}

}  // namespace servopneu::sim
