#include "sim/trace.hpp"

#include <charconv>
#include <stdexcept>

namespace servopneu::sim {

void Trace::add_row(std::initializer_list<double> values) {
  if (values.size() != columns_.size()) throw std::logic_error("trace row has the wrong width");
  data_.insert(data_.end(), values.begin(), values.end());
}

void Trace::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) throw std::logic_error("trace row has the wrong width");
  data_.insert(data_.end(), values.begin(), values.end());
}

std::size_t Trace::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw std::out_of_range("trace has no column '" + name + "'");
}

std::vector<double> Trace::column(const std::string& name) const {
  const std::size_t c = column_index(name);
  std::vector<double> out(rows());
  for (std::size_t r = 0; r < out.size(); ++r) out[r] = at(r, c);
  return out;
}

std::string Trace::to_csv() const {
  std::string out;
  out.reserve(data_.size() * 12 + 256);
  for (std::size_t i = 0; i < columns_.size(); ++i) out += (i ? "," : "") + columns_[i];
  out += '\n';
  char buffer[32];
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t c = 0; c < columns_.size(); ++c) {
      if (c) out += ',';
      // Shortest representation that reads back to the same double.
      const auto result = std::to_chars(buffer, buffer + sizeof buffer, at(r, c));
      out.append(buffer, result.ptr);
    }
    out += '\n';
  }
  return out;
}

}  // namespace servopneu::sim
