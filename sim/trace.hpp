#pragma once
// A run's signals, one row per period, columns named with their units. A run writes its
// rows to a TraceSink: a Trace keeps them in memory (plots, tuning, tests), a TraceFile
// (trace_file.hpp) streams them to disk in bounded memory. Figures that need a second
// look at the rows (metrics.hpp, run_summary.hpp) read them back with for_each_row.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <vector>

namespace servopneu::sim {

class TraceSink {
 public:
  explicit TraceSink(std::vector<std::string> columns) : columns_(std::move(columns)) {}
  virtual ~TraceSink() = default;

  const std::vector<std::string>& columns() const { return columns_; }
  // Index of a named column; throws std::out_of_range for a name it lacks.
  std::size_t column_index(const std::string& name) const;

  // Appends one row; the values must come in column order.
  void add_row(std::initializer_list<double> values);
  void add_row(const std::vector<double>& values);

  virtual std::size_t rows() const = 0;
  // Calls f with every row so far (columns().size() values), in order.
  virtual void for_each_row(const std::function<void(const double* row)>& f) const = 0;

 protected:
  TraceSink(const TraceSink&) = default;
  TraceSink(TraceSink&&) = default;
  TraceSink& operator=(const TraceSink&) = default;
  TraceSink& operator=(TraceSink&&) = default;
  virtual void append_row(const double* values) = 0;

 private:
  std::vector<std::string> columns_;
};

// The CSV form shared by every trace writer: a header row, then full double precision
// (shortest representation that reads back to the same double), so that a trace can be
// compared bit for bit.
void append_csv_header(std::string& out, const std::vector<std::string>& columns);
void append_csv_row(std::string& out, const double* values, std::size_t count);

// append_csv_row's text, row after row, remembering each column's last value and its text: a
// value equal bit for bit to the one above it is copied rather than formatted again. The
// shortest round-trip form (std::to_chars) is the largest part of writing a trace (42 % of a
// 10 s open-loop run's instructions), and a quarter of an open-loop trace's values, half of a
// closed-loop one's, repeat the row above (the valve command, the quantized sensor, the
// status words, the setpoint at rest). The same bytes as append_csv_row.
class CsvRowWriter {
 public:
  void append(std::string& out, const double* values, std::size_t count);

 private:
  struct Cell {
    std::uint64_t bits = 0;
    std::uint32_t size = 0;  // 0: nothing formatted yet
    char text[32];
  };
  std::vector<Cell> last_;
  std::string row_;
};

class Trace final : public TraceSink {
 public:
  explicit Trace(std::vector<std::string> columns) : TraceSink(std::move(columns)) {}
  Trace(const Trace&) = default;
  Trace(Trace&&) = default;
  Trace& operator=(const Trace&) = default;
  Trace& operator=(Trace&&) = default;

  void reserve_rows(std::size_t rows) { data_.reserve(rows * columns().size()); }

  std::size_t rows() const override {
    return columns().empty() ? 0 : data_.size() / columns().size();
  }
  void for_each_row(const std::function<void(const double* row)>& f) const override;
  double at(std::size_t row, std::size_t column) const {
    return data_[row * columns().size() + column];
  }
  std::vector<double> column(const std::string& name) const;

  std::string to_csv() const;

 private:
  void append_row(const double* values) override;

  std::vector<double> data_;
};

}  // namespace servopneu::sim
