#include "io/web/sample_format.hpp"

#include <cstdio>

namespace servopneu::io::web {
namespace {

struct Column {
  const char* name;
  double (*get)(const fw::unit::UnitSnapshot<float>&);
};

using S = fw::unit::UnitSnapshot<float>;
// Plot signals first; the page indexes columns by name from sample_columns_json().
constexpr Column kColumns[] = {
    {"time_s", [](const S& s) { return s.time_us * 1e-6; }},
    {"cycle", [](const S& s) { return double(s.cycle); }},
    {"y_d_m", [](const S& s) { return double(s.y_d_m); }},
    {"y_m", [](const S& s) { return double(s.y_m); }},
    {"y_meas_m", [](const S& s) { return double(s.y_meas_m); }},
    {"v_m_s", [](const S& s) { return double(s.v_m_s); }},
    {"e_m", [](const S& s) { return double(s.e_m); }},
    {"e_dot_m_s", [](const S& s) { return double(s.e_dot_m_s); }},
    {"u_law", [](const S& s) { return double(s.u_law); }},
    {"u", [](const S& s) { return double(s.u); }},
    {"pa_pa", [](const S& s) { return s.has_pressures ? double(s.pa_pa) : -1.0; }},
    {"pb_pa", [](const S& s) { return s.has_pressures ? double(s.pb_pa) : -1.0; }},
    {"statusword", [](const S& s) { return double(s.statusword); }},
    {"state", [](const S& s) { return double(static_cast<int>(s.state)); }},
    {"error_code", [](const S& s) { return double(static_cast<unsigned>(s.error_code)); }},
    {"target_nm", [](const S& s) { return double(s.target_nm); }},
    {"following_error_nm", [](const S& s) { return double(s.following_error_nm); }},
};

void append_number(double v, std::string& out) {
  char buf[32];
  // 8 significant digits: exact for float32 signals, 1 us for time within 100 s.
  const int n = std::snprintf(buf, sizeof buf, "%.8g", v);
  out.append(buf, static_cast<std::size_t>(n));
}

template <typename Sep>
void append_row(const Sample& sample, std::string& out, Sep sep) {
  bool first = true;
  for (const Column& c : kColumns) {
    if (!first) sep();
    first = false;
    append_number(c.get(sample.snapshot), out);
  }
}

}  // namespace

std::string sample_columns_json() {
  std::string out = "[";
  for (const Column& c : kColumns) {
    if (out.size() > 1) out += ',';
    out += '"';
    out += c.name;
    out += '"';
  }
  return out + "]";
}

std::string sample_csv_header() {
  std::string out;
  for (const Column& c : kColumns) {
    if (!out.empty()) out += ',';
    out += c.name;
  }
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
