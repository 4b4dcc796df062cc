#include "sim/report/heat_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/report/svg_plot.hpp"

namespace servopneu::sim::report {

namespace {

std::optional<std::size_t> axis_index(const Grid& grid, const std::string& key) {
  for (std::size_t i = 0; i < grid.axes.size(); ++i)
    if (grid.axes[i].key == key) return i;
  return std::nullopt;
}

bool varies(const Grid& grid, const std::string& key) {
  const auto i = axis_index(grid, key);
  return i && grid.axes[*i].values.size() >= 2;
}

// Red through yellow to green, by pass rate.
std::string rate_color(double rate) {
  struct Rgb {
    double r, g, b;
  };
  constexpr Rgb kStops[] = {{215, 48, 39}, {254, 224, 139}, {26, 152, 80}};
  const double x = std::clamp(rate, 0.0, 1.0) * 2;
  const int k = std::min(1, static_cast<int>(x));
  const double f = x - k;
  const Rgb a = kStops[k], b = kStops[k + 1];
  char buffer[16];
  std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x",
                static_cast<int>(std::lround(a.r + f * (b.r - a.r))),
                static_cast<int>(std::lround(a.g + f * (b.g - a.g))),
                static_cast<int>(std::lround(a.b + f * (b.b - a.b))));
  return buffer;
}

std::string px(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

}  // namespace

std::optional<HeatMap> pass_rate_map(const SweepResult& sweep, const std::string& x_key,
                                     const std::string& y_key) {
  const auto xi = axis_index(sweep.grid, x_key);
  const auto yi = axis_index(sweep.grid, y_key);
  if (!xi || !yi || *xi == *yi) return std::nullopt;
  HeatMap map;
  map.x_key = x_key;
  map.y_key = y_key;
  map.id = "pass_rate_" + x_key + "_x_" + y_key;
  map.title = "Pass rate: " + x_key + " x " + y_key;
  const auto& x_values = sweep.grid.axes[*xi].values;
  const auto& y_values = sweep.grid.axes[*yi].values;
  for (const auto& v : x_values) map.x_values.push_back(display_value(v));
  for (const auto& v : y_values) map.y_values.push_back(display_value(v));
  map.cells.assign(y_values.size(), std::vector<HeatCell>(x_values.size()));
  for (std::size_t i = 0; i < sweep.points.size() && i < sweep.runs.size(); ++i) {
    const auto& values = sweep.points[i].values;
    const auto column = std::find(x_values.begin(), x_values.end(), values[*xi]) - x_values.begin();
    const auto row = std::find(y_values.begin(), y_values.end(), values[*yi]) - y_values.begin();
    auto& cell = map.cells[static_cast<std::size_t>(row)][static_cast<std::size_t>(column)];
    ++cell.runs;
    cell.passed += sweep.runs[i].failure.empty() ? 1 : 0;
  }
  return map;
}

std::vector<std::pair<std::string, std::string>> heat_map_pairs(const Grid& grid,
                                                                std::size_t max_maps) {
  static const std::vector<std::pair<std::string, std::string>> preferred = {
      {kStepKey, "axis.payload_kg"},
      {"demand.from_mm", "axis.spring_n_per_m"},
      {kStepKey, "demand.from_mm"},
      {kStepKey, "axis.inclination_deg"},
      {"supply.pressure_bar_gauge", "axis.inclination_deg"},
      {"axis.preset", "sensor.kind"},
      {"demand.from_mm", "axis.payload_kg"},
  };
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& pair : preferred)
    if (pairs.size() < max_maps && varies(grid, pair.first) && varies(grid, pair.second))
      pairs.push_back(pair);
  if (pairs.empty()) {
    // A grid of other keys: its first two varying keys.
    std::vector<std::string> keys;
    for (const auto& axis : grid.axes)
      if (axis.values.size() >= 2) keys.push_back(axis.key);
    if (keys.size() >= 2) pairs.emplace_back(keys[0], keys[1]);
  }
  return pairs;
}

std::string render_heat_map(const HeatMap& map) {
  constexpr double kCellW = 62, kCellH = 30, kLeft = 110, kTop = 62, kBottom = 44, kRight = 12;
  constexpr double kCharPx = 7.4;  // bold 12 px sans-serif, generously
  const double title_w = 16 + kCharPx * static_cast<double>(map.title.size());
  const double w = std::max(
      {300.0, title_w, kLeft + kCellW * static_cast<double>(map.x_values.size()) + kRight});
  const double h = kTop + kCellH * static_cast<double>(map.y_values.size()) + kBottom;
  std::string out = "<svg class=\"plot heat\" viewBox=\"0 0 " + px(w) + " " + px(h) +
                    "\" width=\"" + px(w) + "\" height=\"" + px(h) +
                    "\" font-family=\"sans-serif\" font-size=\"11\" role=\"img\">\n";
  out += "<title>" + xml_escape(map.title) + "</title>\n";
  out +=
      "<rect x=\"0\" y=\"0\" width=\"" + px(w) + "\" height=\"" + px(h) + "\" fill=\"#ffffff\"/>\n";
  out += "<text x=\"8\" y=\"16\" font-size=\"12\" font-weight=\"bold\">" + xml_escape(map.title) +
         "</text>\n";
  out +=
      "<text x=\"8\" y=\"32\" fill=\"#555555\">pass rate in %, runs per cell in brackets</text>\n";
  for (std::size_t r = 0; r < map.y_values.size(); ++r) {
    const double y = kTop + kCellH * static_cast<double>(r);
    out += "<text x=\"" + px(kLeft - 6) + "\" y=\"" + px(y + kCellH / 2 + 4) +
           "\" text-anchor=\"end\">" + xml_escape(map.y_values[r]) + "</text>\n";
    for (std::size_t c = 0; c < map.x_values.size(); ++c) {
      const double x = kLeft + kCellW * static_cast<double>(c);
      const HeatCell& cell = map.cells[r][c];
      const double rate = cell.runs ? static_cast<double>(cell.passed) / cell.runs : 0.0;
      out += "<rect x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(kCellW - 2) +
             "\" height=\"" + px(kCellH - 2) + "\" fill=\"" +
             (cell.runs ? rate_color(rate) : std::string("#eeeeee")) + "\"><title>" +
             xml_escape(map.x_key + " = " + map.x_values[c] + ", " + map.y_key + " = " +
                        map.y_values[r]) +
             ": " + std::to_string(cell.passed) + " of " + std::to_string(cell.runs) +
             " pass</title></rect>\n";
      char text[48];
      if (cell.runs) {
        std::snprintf(text, sizeof text, "%.0f (%zu)", 100.0 * rate, cell.runs);
      } else {
        std::snprintf(text, sizeof text, "-");
      }
      out += "<text x=\"" + px(x + kCellW / 2 - 1) + "\" y=\"" + px(y + kCellH / 2 + 3) +
             "\" text-anchor=\"middle\">" + text + "</text>\n";
    }
  }
  for (std::size_t c = 0; c < map.x_values.size(); ++c) {
    const double x = kLeft + kCellW * static_cast<double>(c) + kCellW / 2 - 1;
    out += "<text x=\"" + px(x) + "\" y=\"" +
           px(kTop + kCellH * static_cast<double>(map.y_values.size()) + 14) +
           "\" text-anchor=\"middle\">" + xml_escape(map.x_values[c]) + "</text>\n";
  }
  out += "<text x=\"" + px(kLeft + kCellW * static_cast<double>(map.x_values.size()) / 2) +
         "\" y=\"" + px(h - 8) + "\" text-anchor=\"middle\">" + xml_escape(map.x_key) + "</text>\n";
  // The row key above its values (a rotated label would run into them).
  out += "<text x=\"8\" y=\"" + px(kTop - 8) + "\" font-style=\"italic\">" + xml_escape(map.y_key) +
         " (rows)</text>\n";
  out += "</svg>\n";
  return out;
}

}  // namespace servopneu::sim::report
