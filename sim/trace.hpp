#pragma once
// A run's signals, one row per period, columns named with their units.
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

namespace servopneu::sim {

class Trace {
 public:
  explicit Trace(std::vector<std::string> columns) : columns_(std::move(columns)) {}

  void reserve_rows(std::size_t rows) { data_.reserve(rows * columns_.size()); }
  // Appends one row; the values must come in column order.
  void add_row(std::initializer_list<double> values);
  void add_row(const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return columns_.empty() ? 0 : data_.size() / columns_.size(); }
  double at(std::size_t row, std::size_t column) const {
    return data_[row * columns_.size() + column];
  }
  // Index of a named column; throws std::out_of_range for a name it lacks.
  std::size_t column_index(const std::string& name) const;
  std::vector<double> column(const std::string& name) const;

  // CSV with a header row; full double precision so a trace can be compared bit for bit.
  std::string to_csv() const;

 private:
  std::vector<std::string> columns_;
  std::vector<double> data_;
};

}  // namespace servopneu::sim
