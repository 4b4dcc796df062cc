#include "sim/trace.hpp"

#include <bit>
#include <charconv>
#include <cstring>
#include <stdexcept>

namespace servopneu::sim {

std::size_t TraceSink::column_index(const std::string& name) const {
  for (std::size_t i = 0; i < columns_.size(); ++i)
    if (columns_[i] == name) return i;
  throw std::out_of_range("trace has no column '" + name + "'");
}

void TraceSink::add_row(std::initializer_list<double> values) {
  if (values.size() != columns_.size()) throw std::logic_error("trace row has the wrong width");
  append_row(values.begin());
}

void TraceSink::add_row(const std::vector<double>& values) {
  if (values.size() != columns_.size()) throw std::logic_error("trace row has the wrong width");
  append_row(values.data());
}

void append_csv_header(std::string& out, const std::vector<std::string>& columns) {
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += '\n';
}

void append_csv_row(std::string& out, const double* values, std::size_t count) {
  char buffer[32];
  for (std::size_t c = 0; c < count; ++c) {
    if (c) out += ',';
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, values[c]);
    out.append(buffer, result.ptr);
  }
  out += '\n';
}

void CsvRowWriter::append(std::string& out, const double* values, std::size_t count) {
  if (last_.size() != count) last_.assign(count, Cell{});
  // At most 24 characters per value (the shortest form of any double) and a separator.
  row_.resize(count * (sizeof(Cell::text) + 1) + 1);
  char* p = row_.data();
  for (std::size_t c = 0; c < count; ++c) {
    if (c) *p++ = ',';
    Cell& cell = last_[c];
    const auto bits = std::bit_cast<std::uint64_t>(values[c]);
    if (cell.size == 0 || cell.bits != bits) {
      const auto result = std::to_chars(cell.text, cell.text + sizeof cell.text, values[c]);
      cell.size = static_cast<std::uint32_t>(result.ptr - cell.text);
      cell.bits = bits;
    }
    // The whole buffer (the text is at most 24 characters and row_ has room for every cell's
    // buffer): a fixed-size copy is two vector moves inline, not a call to memcpy for every
    // value (8 % of a run's samples).
    std::memcpy(p, cell.text, sizeof cell.text);
    p += cell.size;
  }
  *p++ = '\n';
  out.append(row_.data(), p);
}

void Trace::append_row(const double* values) {
  data_.insert(data_.end(), values, values + columns().size());
}

void Trace::for_each_row(const std::function<void(const double* row)>& f) const {
  const std::size_t width = columns().size();
  for (std::size_t r = 0; r < rows(); ++r) f(data_.data() + r * width);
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
  append_csv_header(out, columns());
  const std::size_t width = columns().size();
  CsvRowWriter writer;
  for (std::size_t r = 0; r < rows(); ++r) writer.append(out, data_.data() + r * width, width);
  return out;
}

}  // namespace servopneu::sim
