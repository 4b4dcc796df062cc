#pragma once
// The last N published ticks, numbered: the one store behind the live stream (each page
// reads what follows the last sequence number it sent) and the recording (/api/record).
// A page that falls more than N samples behind loses the oldest ones; the gap is counted
// as drops for that page.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <vector>

#include "firmware/unit/unit_snapshot.hpp"

namespace servopneu::io::web {

struct Sample {
  fw::unit::UnitSnapshot<float> snapshot{};
  std::int64_t publish_ns = 0;  // steady clock when the tick published it
};

class SampleHistory {
 public:
  explicit SampleHistory(std::size_t capacity);

  // Collector thread: appends and wakes the readers.
  void append(const Sample* samples, std::size_t count);

  // Any thread. Copies the samples numbered [from, newest] (at most `max`) into `out`;
  // returns the sequence number after the last one copied. Samples older than the
  // history are skipped: `skipped` gets their count.
  std::uint64_t read_from(std::uint64_t from, std::size_t max, std::vector<Sample>& out,
                          std::uint64_t& skipped) const;
  // Waits until a sample numbered >= `from` exists, or the timeout, or close().
  bool wait_for(std::uint64_t from, std::chrono::milliseconds timeout) const;
  // The sequence number the next sample will get.
  std::uint64_t next_seq() const;
  void close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable grown_;
  std::vector<Sample> ring_;
  std::uint64_t next_ = 0;  // sequence number of the next sample
  bool closed_ = false;
};

}  // namespace servopneu::io::web
