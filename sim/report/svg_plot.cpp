#include "sim/report/svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace servopneu::sim::report {

namespace {

// Margins of the plot area inside the SVG, in px: room for tick labels and axis labels.
constexpr double kLeft = 64, kRight = 14, kTop = 26, kBottom = 40;

struct Box {
  double x0, y0, x1, y1;  // pixel rectangle of the plot area
};

struct Point {
  double x, y;
};

std::pair<double, double> padded(double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {-1, 1};
  if (hi - lo <= std::abs(hi) * 1e-12) {
    const double half = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    return {lo - half, hi + half};
  }
  const double pad = 0.03 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::pair<double, double> data_range(const std::vector<Series>& series, bool along_x) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const auto& s : series) {
    if (s.guide) continue;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      const double v = along_x ? s.x[i] : s.y[i];
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  return padded(lo, hi);
}

// Liang-Barsky: the part of segment a-b inside the box, if any.
bool clip(Point& a, Point& b, const Box& box) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  double t0 = 0, t1 = 1;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {a.x - box.x0, box.x1 - a.x, a.y - box.y0, box.y1 - a.y};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0) {
      t0 = std::max(t0, t);
    } else {
      t1 = std::min(t1, t);
    }
    if (t0 > t1) return false;
  }
  const Point start{a.x + t0 * dx, a.y + t0 * dy};
  const Point end{a.x + t1 * dx, a.y + t1 * dy};
  a = start;
  b = end;
  return true;
}

struct Scale {
  double lo, hi, p0, p1;  // data range mapped onto pixels p0..p1
  double operator()(double v) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

std::string px(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", v);
  return buffer;
}

std::string polylines(const Series& s, const Box& box, const Scale& to_x, const Scale& to_y,
                      std::size_t buckets) {
  const auto kept = decimate_min_max(s.x, s.y, buckets);
  std::vector<std::vector<Point>> lines;
  bool open = false;
  for (std::size_t k = 1; k < kept.size(); ++k) {
    const std::size_t i = kept[k - 1], j = kept[k];
    if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]) || !std::isfinite(s.x[j]) ||
        !std::isfinite(s.y[j])) {
      open = false;
      continue;
    }
    Point a{to_x(s.x[i]), to_y(s.y[i])};
    Point b{to_x(s.x[j]), to_y(s.y[j])};
    const Point b_unclipped = b;
    if (!clip(a, b, box)) {
      open = false;
      continue;
    }
    if (!open) lines.push_back({a});
    lines.back().push_back(b);
    // The line continues only if b is the real point, not where it left the box.
    open = b.x == b_unclipped.x && b.y == b_unclipped.y;
  }
  if (kept.size() == 1 && std::isfinite(s.x[kept[0]]) && std::isfinite(s.y[kept[0]])) {
    const Point p{to_x(s.x[kept[0]]), to_y(s.y[kept[0]])};
    if (p.x >= box.x0 && p.x <= box.x1 && p.y >= box.y0 && p.y <= box.y1) lines.push_back({p, p});
  }
  std::string out;
  for (const auto& line : lines) {
    out += "<polyline fill=\"none\" stroke=\"" + xml_escape(s.color) + "\" stroke-width=\"" +
           (s.guide ? "1" : "1.3") + "\"";
    if (s.dashed) out += " stroke-dasharray=\"5 3\"";
    out += " points=\"";
    for (std::size_t k = 0; k < line.size(); ++k)
      out += (k ? " " : "") + px(line[k].x) + "," + px(line[k].y);
    out += "\"/>\n";
  }
  return out;
}

// The legend, and the top of the plot area below it: rows under the title that wrap at the
// plot's width (so it never covers data or the title), or a column at the right.
std::string legend_svg(const Plot& plot, double w, double& top) {
  std::string out;
  auto item = [&out](const Series& series, double x, double y) {
    out += "<line x1=\"" + px(x) + "\" y1=\"" + px(y - 4) + "\" x2=\"" + px(x + 18) + "\" y2=\"" +
           px(y - 4) + "\" stroke=\"" + xml_escape(series.color) + "\" stroke-width=\"2\"" +
           (series.dashed ? " stroke-dasharray=\"5 3\"" : "") + "/>\n";
    out += "<text x=\"" + px(x + 22) + "\" y=\"" + px(y) + "\">" + xml_escape(series.label) +
           "</text>\n";
  };
  if (plot.legend_column_px > 0) {
    double y = top + 8;
    for (const auto& series : plot.series) {
      item(series, w - kRight - plot.legend_column_px + 10, y);
      y += 14;
    }
    return out;
  }
  if (plot.series.size() < 2) return out;  // one line: the title and the axis say it
  constexpr double kRow = 14, kCharPx = 6.2;
  double x = kLeft, y = 30;
  for (const auto& series : plot.series) {
    const double item_w = 30 + kCharPx * static_cast<double>(series.label.size());
    if (x > kLeft && x + item_w > w - kRight) {
      x = kLeft;
      y += kRow;
    }
    item(series, x, y);
    x += item_w;
  }
  top = y + 8;
  return out;
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::vector<std::size_t> decimate_min_max(const std::vector<double>& x,
                                          const std::vector<double>& y, std::size_t buckets) {
  const std::size_t n = std::min(x.size(), y.size());
  std::vector<std::size_t> kept;
  if (buckets == 0 || n <= 4 * buckets) {
    kept.resize(n);
    for (std::size_t i = 0; i < n; ++i) kept[i] = i;
    return kept;
  }
  kept.reserve(6 * buckets);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t first = b * n / buckets;
    const std::size_t last = (b + 1) * n / buckets - 1;
    std::size_t picks[6] = {first, last, first, first, first, first};
    for (std::size_t i = first; i <= last; ++i) {
      // A NaN never wins a comparison, so it is never picked as an extreme.
      if (x[i] < x[picks[2]] || std::isnan(x[picks[2]])) picks[2] = i;
      if (x[i] > x[picks[3]] || std::isnan(x[picks[3]])) picks[3] = i;
      if (y[i] < y[picks[4]] || std::isnan(y[picks[4]])) picks[4] = i;
      if (y[i] > y[picks[5]] || std::isnan(y[picks[5]])) picks[5] = i;
    }
    std::sort(std::begin(picks), std::end(picks));
    for (const std::size_t i : picks)
      if (kept.empty() || kept.back() != i) kept.push_back(i);
  }
  return kept;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi) || target < 1) return {};
  const double raw = (hi - lo) / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  for (double k = std::ceil(lo / step - 1e-9); k * step <= hi + step * 1e-9; k += 1) {
    const double v = k * step;
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  const int decimals =
      step > 0 ? std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9))) : 0;
  char buffer[48];
  if (std::abs(value) >= 1e6 || (value != 0 && std::abs(value) < 1e-4 && decimals > 6)) {
    std::snprintf(buffer, sizeof buffer, "%.3g", value);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  }
  return buffer;
}

std::string render_svg(const Plot& plot) {
  const double w = plot.width_px, h = plot.height_px;
  double top = kTop;
  const std::string legend = legend_svg(plot, w, top);
  const Box box{kLeft, top, w - kRight - plot.legend_column_px, h - kBottom};
  // A fixed range must be a range: an empty one is widened like constant data.
  auto fixed = [](std::pair<double, double> r) {
    return r.second > r.first ? r : padded(r.first, r.second);
  };
  const auto [x_lo, x_hi] = plot.x_range ? fixed(*plot.x_range) : data_range(plot.series, true);
  const auto [y_lo, y_hi] = plot.y_range ? fixed(*plot.y_range) : data_range(plot.series, false);
  const Scale sx{x_lo, x_hi, box.x0, box.x1};
  const Scale sy{y_lo, y_hi, box.y1, box.y0};

  std::string out = "<svg class=\"plot\" viewBox=\"0 0 " + px(w) + " " + px(h) + "\" width=\"" +
                    px(w) + "\" height=\"" + px(h) +
                    "\" font-family=\"sans-serif\" font-size=\"11\" role=\"img\">\n";
  out += "<title>" + xml_escape(plot.title) + "</title>\n";
  out +=
      "<rect x=\"0\" y=\"0\" width=\"" + px(w) + "\" height=\"" + px(h) + "\" fill=\"#ffffff\"/>\n";
  out += "<text x=\"" + px(box.x0) + "\" y=\"16\" font-size=\"12\" font-weight=\"bold\">" +
         xml_escape(plot.title) + "</text>\n";

  const auto x_ticks = nice_ticks(x_lo, x_hi);
  const auto y_ticks = nice_ticks(y_lo, y_hi, 5);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : x_hi - x_lo;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : y_hi - y_lo;
  for (const double t : x_ticks) {
    const double p = sx(t);
    out += "<line x1=\"" + px(p) + "\" y1=\"" + px(box.y0) + "\" x2=\"" + px(p) + "\" y2=\"" +
           px(box.y1) + "\" stroke=\"#e4e4e4\"/>\n";
    out += "<text x=\"" + px(p) + "\" y=\"" + px(box.y1 + 14) + "\" text-anchor=\"middle\">" +
           tick_label(t, x_step) + "</text>\n";
  }
  for (const double t : y_ticks) {
    const double p = sy(t);
    out += "<line x1=\"" + px(box.x0) + "\" y1=\"" + px(p) + "\" x2=\"" + px(box.x1) + "\" y2=\"" +
           px(p) + "\" stroke=\"#e4e4e4\"/>\n";
    out += "<text x=\"" + px(box.x0 - 4) + "\" y=\"" + px(p + 4) + "\" text-anchor=\"end\">" +
           tick_label(t, y_step) + "</text>\n";
  }
  // The zero lines, where they fall inside: the target in a phase plane, u = 0.
  if (x_lo < 0 && x_hi > 0)
    out += "<line x1=\"" + px(sx(0)) + "\" y1=\"" + px(box.y0) + "\" x2=\"" + px(sx(0)) +
           "\" y2=\"" + px(box.y1) + "\" stroke=\"#9a9a9a\"/>\n";
  if (y_lo < 0 && y_hi > 0)
    out += "<line x1=\"" + px(box.x0) + "\" y1=\"" + px(sy(0)) + "\" x2=\"" + px(box.x1) +
           "\" y2=\"" + px(sy(0)) + "\" stroke=\"#9a9a9a\"/>\n";
  out += "<rect x=\"" + px(box.x0) + "\" y=\"" + px(box.y0) + "\" width=\"" + px(box.x1 - box.x0) +
         "\" height=\"" + px(box.y1 - box.y0) + "\" fill=\"none\" stroke=\"#444444\"/>\n";
  out += "<text x=\"" + px((box.x0 + box.x1) / 2) + "\" y=\"" + px(h - 8) +
         "\" text-anchor=\"middle\">" + xml_escape(plot.x_label) + "</text>\n";
  out += "<text transform=\"translate(14 " + px((box.y0 + box.y1) / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + xml_escape(plot.y_label) + "</text>\n";

  for (const auto& s : plot.series) out += polylines(s, box, sx, sy, plot.max_buckets);

  out += legend;
  out += "</svg>\n";
  return out;
}

}  // namespace servopneu::sim::report
