#pragma once
// A trace streamed to a CSV file (trace.csv) in bounded memory, whatever the run's length:
// rows are formatted into a buffer written out as it fills, to a temporary file that
// becomes `path` only on commit() (output_files.hpp). Reading the rows back
// (for_each_row) parses that file again, so figures over the whole run need no copy of
// it in memory.
#include <string>

#include "sim/output_files.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

class TraceFile final : public TraceSink {
 public:
  TraceFile(std::string path, std::vector<std::string> columns);

  std::size_t rows() const override { return rows_; }
  void for_each_row(const std::function<void(const double* row)>& f) const override;
  // Every row written and on disk, and the file in place at `path`.
  void commit();

 private:
  void append_row(const double* values) override;
  void flush() const;

  static constexpr std::size_t kBufferBytes = 1 << 20;
  mutable AtomicFile file_;
  mutable std::string buffer_;
  std::size_t rows_ = 0;
};

}  // namespace servopneu::sim
