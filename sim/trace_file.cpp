#include "sim/trace_file.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "sim/prefault.hpp"

namespace servopneu::sim {

TraceFile::TraceFile(std::string path, std::vector<std::string> columns, std::size_t memory_values)
    : TraceSink(std::move(columns)), memory_values_(memory_values), file_(std::move(path)) {
  buffer_.reserve(kBufferBytes + 4096);
  append_csv_header(buffer_, this->columns());
}

void TraceFile::reserve_rows(std::size_t rows) {
  values_.reserve(std::min(rows * columns().size(), memory_values_));
  prefault_for_writing(values_.data(), values_.capacity() * sizeof(double));
}

void TraceFile::append_row(const double* values) {
  const std::size_t width = columns().size();
  csv_.append(buffer_, values, width);
  ++rows_;
  if (!spilled_) {
    if (values_.size() + width <= memory_values_) {
      values_.insert(values_.end(), values, values + width);
    } else {
      spilled_ = true;
      values_ = std::vector<double>();
    }
  }
  if (buffer_.size() >= kBufferBytes) flush();
}

void TraceFile::flush() const {
  file_.write(buffer_);
  buffer_.clear();
}

void TraceFile::commit() {
  sync();
  publish();
}

void TraceFile::sync() {
  flush();
  file_.sync();
}

void TraceFile::for_each_row(const std::function<void(const double* row)>& f) const {
  if (spilled_) {
    for_each_row_from_file(f);
    return;
  }
  const std::size_t width = columns().size();
  for (std::size_t r = 0; r < rows_; ++r) f(values_.data() + r * width);
}

void TraceFile::for_each_row_from_file(const std::function<void(const double* row)>& f) const {
  flush();
  std::ifstream in(file_.temporary_path(), std::ios::binary);
  const auto fail = [this](const std::string& what) {
    return std::runtime_error(file_.temporary_path() + ": reading the trace back: " + what);
  };
  if (!in) throw fail("cannot open");
  const std::size_t width = columns().size();
  std::vector<double> row(width);
  std::string line;
  std::getline(in, line);  // the header
  std::size_t seen = 0;
  while (std::getline(in, line)) {
    const char* p = line.data();
    const char* end = p + line.size();
    for (std::size_t c = 0; c < width; ++c) {
      const auto [next, ec] = std::from_chars(p, end, row[c]);
      if (ec != std::errc() || (c + 1 < width ? next == end || *next != ',' : next != end))
        throw fail("malformed row " + std::to_string(seen + 1));
      p = next + 1;
    }
    f(row.data());
    ++seen;
  }
  if (seen != rows_) throw fail("expected " + std::to_string(rows_) + " rows");
}

}  // namespace servopneu::sim
