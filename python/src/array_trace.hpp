#pragma once
// A TraceSink writing into memory the caller allocated (a numpy array, a slice of a batch's
// array), so a run fills the array Python reads without a copy and without the GIL.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "sim/scenario.hpp"
#include "sim/trace.hpp"

namespace servopneu::python {

class ArrayTrace final : public sim::TraceSink {
 public:
  ArrayTrace(std::vector<std::string> columns, double* data, std::size_t capacity_rows)
      : TraceSink(std::move(columns)), data_(data), capacity_(capacity_rows) {}

  std::size_t rows() const override { return rows_; }
  void for_each_row(const std::function<void(const double* row)>& f) const override {
    for (std::size_t r = 0; r < rows_; ++r) f(data_ + r * columns().size());
  }

 private:
  void append_row(const double* values) override {
    if (rows_ == capacity_) throw std::length_error("ArrayTrace: more rows than allocated");
    std::copy(values, values + columns().size(), data_ + rows_ * columns().size());
    ++rows_;
  }

  double* data_;
  std::size_t capacity_;
  std::size_t rows_ = 0;
};

// The rows a run writes at most: one per period, and the open loop's initial row.
inline std::size_t row_capacity(const sim::Scenario& scenario) {
  return static_cast<std::size_t>(std::llround(scenario.run.duration_s / scenario.run.period_s)) +
         1;
}

}  // namespace servopneu::python
