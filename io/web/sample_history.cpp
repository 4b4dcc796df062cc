#include "io/web/sample_history.hpp"

#include <algorithm>

namespace servopneu::io::web {

SampleHistory::SampleHistory(std::size_t capacity) : ring_(std::max<std::size_t>(capacity, 1)) {}

void SampleHistory::append(const Sample* samples, std::size_t count) {
  if (count == 0) return;
  {
    std::lock_guard lock(mutex_);
    for (std::size_t i = 0; i < count; ++i) {
      ring_[next_ % ring_.size()] = samples[i];
      ++next_;
    }
  }
  grown_.notify_all();
}

std::uint64_t SampleHistory::read_from(std::uint64_t from, std::size_t max,
                                       std::vector<Sample>& out, std::uint64_t& skipped) const {
  std::lock_guard lock(mutex_);
  const std::uint64_t oldest = next_ > ring_.size() ? next_ - ring_.size() : 0;
  skipped = from < oldest ? oldest - from : 0;
  std::uint64_t seq = std::max(from, oldest);
  for (std::size_t n = 0; seq < next_ && n < max; ++seq, ++n) {
    out.push_back(ring_[seq % ring_.size()]);
  }
  return seq;
}

bool SampleHistory::wait_for(std::uint64_t from, std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  return grown_.wait_for(lock, timeout, [&] { return closed_ || next_ > from; }) && !closed_;
}

std::uint64_t SampleHistory::next_seq() const {
  std::lock_guard lock(mutex_);
  return next_;
}

void SampleHistory::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  grown_.notify_all();
}

bool SampleHistory::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace servopneu::io::web
