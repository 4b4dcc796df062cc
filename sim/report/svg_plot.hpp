#pragma once
// Line plots as inline SVG, for a report that opens from disk with no scripts or external
// resources: axes with "nice" ticks, labels, a legend, polylines clipped to the plot area,
// and a decimation that keeps every extreme so a spike or a limit cycle stays visible.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace servopneu::sim::report {

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;
  std::string color = "#1f77b4";
  bool dashed = false;
  // A line drawn for reference (a sliding line, a layer's edge): thinner, and left out of
  // the automatic range so it never zooms the data away.
  bool guide = false;
};

struct Plot {
  std::string id;  // short file-name stem for downloads: "phase_plane"
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<Series> series;
  // Fixed limits; without them the data's own range (NaN points ignored).
  std::optional<std::pair<double, double>> x_range;
  std::optional<std::pair<double, double>> y_range;
  int width_px = 560;
  int height_px = 290;
  std::size_t max_buckets = 300;  // decimation: at most ~4 points per bucket are drawn
  // > 0: the legend is a column of this width at the right instead of a row along the top
  // (for plots with many series).
  int legend_column_px = 0;
};

// The SVG element, without an xmlns (inline in HTML5 the parser supplies the namespace).
std::string render_svg(const Plot& plot);

// Indices to draw: of each of `buckets` equal slices of the index range, the first and the
// last point and those with the smallest and largest x and y, in their original order.
// Every global extreme of x and y is kept; with fewer points than 4 per bucket, all are.
std::vector<std::size_t> decimate_min_max(const std::vector<double>& x,
                                          const std::vector<double>& y, std::size_t buckets);

// Round numbers (1, 2 or 5 times a power of ten) covering [lo, hi], about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A tick value with as many decimals as its step needs.
std::string tick_label(double value, double step);

std::string xml_escape(std::string_view text);

}  // namespace servopneu::sim::report
