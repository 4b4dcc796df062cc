#include "io/web/sample_format.hpp"

#include <cstdio>

namespace servopneu::io::web {
namespace {

void append_number(double v, std::string& out) {
  char buf[32];
  // 8 significant digits: exact for float32 signals, 1 us for time within 100 s.
  const int n = std::snprintf(buf, sizeof buf, "%.8g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

// The page's columns: time_s (the tick's time_us in seconds, the plots' x axis), then the
// snapshot signals marked for the page (fw::unit::kSignals), in that list's order and
// under its names. The page finds its columns by name from sample_columns_json().
constexpr const char* kTimeColumn = "time_s";

template <typename F>
void for_each_web_signal(F&& f) {
  for (const auto& signal : fw::unit::kSignals<float>) {
    if (signal.views & fw::unit::signal_view::web) f(signal);
  }
}

template <typename Sep>
void append_row(const Sample& sample, std::string& out, Sep sep) {
  append_number(sample.snapshot.time_us * 1e-6, out);
  for_each_web_signal([&](const auto& signal) {
    sep();
    append_number(signal.get(sample.snapshot), out);
  });
}

}  // namespace

std::string sample_columns_json() {
  std::string out = std::string("[\"") + kTimeColumn + '"';
  for_each_web_signal([&](const auto& signal) {
    out += ",\"";
    out += signal.object.name;
    out += '"';
  });
  return out + "]";
}

std::string sample_csv_header() {
  std::string out = kTimeColumn;
  for_each_web_signal([&](const auto& signal) {
    out += ',';
    out += signal.object.name;
  });
  return out + "\n";
}

void append_sample_json(const Sample& sample, std::string& out) {
  out += '[';
  append_row(sample, out, [&] { out += ','; });
  out += ']';
}

void append_sample_csv(const Sample& sample, std::string& out) {
  append_row(sample, out, [&] { out += ','; });
  out += '\n';
}

}  // namespace servopneu::io::web
