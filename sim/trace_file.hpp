#pragma once
// A trace streamed to a CSV file (trace.csv) in bounded memory, whatever the run's length:
// rows are formatted into a buffer written out as it fills, to a temporary file that
// becomes `path` only on commit() (output_files.hpp). Reading the rows back
// (for_each_row) uses a copy of the values kept in memory while the run is short (up to
// kMemoryValues doubles, 32 MB: a 10 s run at 2 ms keeps 0.5 MB) and parses the file again
// beyond that, so figures over a run of any length stay in bounded memory. Both give the
// same doubles: the CSV holds each value's shortest round-trip form.
#include <string>
#include <vector>

#include "sim/output_files.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

class TraceFile final : public TraceSink {
 public:
  static constexpr std::size_t kMemoryValues = std::size_t{4} << 20;
  // memory_values: how many values the in-memory copy holds at most (tests lower it).
  TraceFile(std::string path, std::vector<std::string> columns,
            std::size_t memory_values = kMemoryValues);

  // The in-memory copy's room for this many rows (within memory_values), taken at once
  // rather than grown row by row.
  void reserve_rows(std::size_t rows);

  std::size_t rows() const override { return rows_; }
  void for_each_row(const std::function<void(const double* row)>& f) const override;
  // Every row written and on disk, and the file in place at `path`: sync() then publish().
  void commit();
  // Every row written and on disk, still under the temporary name (AtomicFile::sync).
  void sync();
  void publish() { file_.publish(); }

 private:
  void append_row(const double* values) override;
  void flush() const;

  void for_each_row_from_file(const std::function<void(const double* row)>& f) const;

  // Small enough to stay in cache and be reused: a 1 MB buffer cost a page fault per 4 KB
  // filled, more than the write itself (perf on a 10 s run).
  static constexpr std::size_t kBufferBytes = 64 << 10;
  std::size_t memory_values_;
  mutable AtomicFile file_;
  mutable std::string buffer_;
  CsvRowWriter csv_;
  std::size_t rows_ = 0;
  std::vector<double> values_;  // every row's values while within kMemoryValues
  bool spilled_ = false;        // beyond it: read back from the file
};

}  // namespace servopneu::sim
