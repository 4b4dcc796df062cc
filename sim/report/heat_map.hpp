#pragma once
// Robustness as heat maps: the pass rate of a sweep over two of its grid keys (every other
// key pooled), as an inline SVG grid of coloured cells with the rate and the runs written in.
#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sim/sweep.hpp"

namespace servopneu::sim::report {

struct HeatCell {
  std::size_t runs = 0;
  std::size_t passed = 0;
};

struct HeatMap {
  std::string id;  // file-name stem for downloads
  std::string title;
  std::string x_key, y_key;
  std::vector<std::string> x_values, y_values;  // as displayed, in grid order
  std::vector<std::vector<HeatCell>> cells;     // cells[row = y][column = x]
};

// The pass rate over x_key (columns) and y_key (rows); nullopt unless both are grid keys
// of the sweep.
std::optional<HeatMap> pass_rate_map(const SweepResult& sweep, const std::string& x_key,
                                     const std::string& y_key);

// The pairs of keys worth a map for this grid: the move against the load and the start
// against the spring first (the thesis's step x payload and position x load), then the
// rest of a fixed list, each only if both keys vary in the grid; at most `max_maps`.
std::vector<std::pair<std::string, std::string>> heat_map_pairs(const Grid& grid,
                                                                std::size_t max_maps = 4);

std::string render_heat_map(const HeatMap& map);

}  // namespace servopneu::sim::report
