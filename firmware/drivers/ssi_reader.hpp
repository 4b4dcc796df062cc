#pragma once
// Reader of the absolute transducer's SSI frame (Balluff BTL-S101 class, 1 um per count):
//   raw bits 24..1: 24-bit Gray code of the position count; bit 0: alarm (1 = alarm);
//   bits 31..25 must be zero (the frame has 25 significant bits).
// Checks, in order: no frame, line stuck high (all 25 bits ones), bits beyond the frame,
// alarm bit, position outside the configured range, jump from the last accepted position
// larger than the configured maximum per tick (times the ticks since that position, so
// that a few lost frames do not lock the reader out). A rejected frame leaves the last
// accepted position in place; every kind of error has its own counter.
#include <cstdint>

#include "firmware/drivers/gray_code.hpp"
#include "firmware/hal.hpp"

namespace servopneu::fw::drivers {

enum class SsiStatus : std::uint8_t {
  ok,
  no_frame,
  stuck_high,
  bad_frame,  // bits above bit 24 set
  alarm,
  out_of_range,
  implausible_jump,
};

inline constexpr int kSsiStatusCount = 7;

constexpr const char* name(SsiStatus s) {
  switch (s) {
    case SsiStatus::ok:
      return "ok";
    case SsiStatus::no_frame:
      return "no_frame";
    case SsiStatus::stuck_high:
      return "stuck_high";
    case SsiStatus::bad_frame:
      return "bad_frame";
    case SsiStatus::alarm:
      return "alarm";
    case SsiStatus::out_of_range:
      return "out_of_range";
    case SsiStatus::implausible_jump:
      return "implausible_jump";
  }
  return "?";
}

struct SsiConfig {
  std::int32_t min_count = 0;
  std::int32_t max_count = (1 << 24) - 1;
  // 1 um counts, 2 ms ticks: 2000 counts per tick is 1 m/s, twice what the axis reaches.
  std::int32_t max_jump_counts_per_tick = 2000;
};

struct SsiReading {
  SsiStatus status = SsiStatus::no_frame;
  std::int32_t count = 0;  // this frame's count if ok, else the last accepted one
};

class SsiReader {
 public:
  static constexpr std::uint32_t kFrameMask = (1u << 25) - 1;

  explicit SsiReader(const SsiConfig& cfg = {}) : cfg_(cfg) {}

  void configure(const SsiConfig& cfg) { cfg_ = cfg; }

  // Forgets the last position: the next valid frame is accepted without a jump check.
  void reset() {
    has_last_ = false;
    ticks_since_ok_ = 0;
  }

  SsiReading read(Hal& hal) {
    std::uint32_t raw = 0;
    const bool got = hal.ssi_read_frame(raw);
    return decode(got, raw);
  }

  // One tick: `got_frame` is what the hal returned, `raw` the bits it clocked.
  SsiReading decode(bool got_frame, std::uint32_t raw) {
    const SsiStatus s = check(got_frame, raw);
    if (s != SsiStatus::ok) {
      ++errors_[static_cast<int>(s)];
      if (ticks_since_ok_ < kMaxTicksSinceOk) ++ticks_since_ok_;
      ++consecutive_errors_;
      return {s, last_count_};
    }
    last_count_ = candidate_;
    has_last_ = true;
    ticks_since_ok_ = 0;
    consecutive_errors_ = 0;
    ++frames_ok_;
    return {SsiStatus::ok, last_count_};
  }

  std::uint32_t errors(SsiStatus s) const { return errors_[static_cast<int>(s)]; }
  std::uint32_t total_errors() const {
    std::uint32_t sum = 0;
    for (int i = 1; i < kSsiStatusCount; ++i) sum += errors_[i];
    return sum;
  }
  std::uint32_t consecutive_errors() const { return consecutive_errors_; }
  std::uint32_t frames_ok() const { return frames_ok_; }
  std::int32_t last_count() const { return last_count_; }
  bool has_position() const { return has_last_; }

 private:
  static constexpr std::uint32_t kMaxTicksSinceOk = 1000;

  SsiStatus check(bool got_frame, std::uint32_t raw) {
    if (!got_frame) return SsiStatus::no_frame;
    // A line held high clocks ones whatever the frame length.
    if ((raw & kFrameMask) == kFrameMask) return SsiStatus::stuck_high;
    if ((raw & ~kFrameMask) != 0) return SsiStatus::bad_frame;
    if ((raw & 1u) != 0) return SsiStatus::alarm;
    candidate_ = static_cast<std::int32_t>(gray_to_binary(raw >> 1));
    if (candidate_ < cfg_.min_count || candidate_ > cfg_.max_count) return SsiStatus::out_of_range;
    if (has_last_) {
      const std::int64_t jump = static_cast<std::int64_t>(candidate_) - last_count_;
      const std::int64_t allowed =
          static_cast<std::int64_t>(cfg_.max_jump_counts_per_tick) * (ticks_since_ok_ + 1);
      if (jump > allowed || -jump > allowed) return SsiStatus::implausible_jump;
    }
    return SsiStatus::ok;
  }

  SsiConfig cfg_;
  bool has_last_ = false;
  std::int32_t last_count_ = 0;
  std::int32_t candidate_ = 0;
  std::uint32_t ticks_since_ok_ = 0;
  std::uint32_t consecutive_errors_ = 0;
  std::uint32_t frames_ok_ = 0;
  std::uint32_t errors_[kSsiStatusCount] = {};
};

}  // namespace servopneu::fw::drivers
