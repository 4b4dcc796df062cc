#pragma once
// RTU framing by silence (Modbus over serial line V1.02, 2.5.1.1): a frame ends after 3.5
// character times without a byte; a gap of more than 1.5 character times inside a frame
// spoils it (it is dropped whole when it ends). Above 19200 baud the specification fixes
// the times at 750 us and 1750 us. Bytes come in with the time they arrived at (a
// microsecond clock that may wrap: only differences are used).
#include <cstddef>
#include <cstdint>

namespace servopneu::fw::link {

inline constexpr std::size_t kRtuMaxFrame = 256;  // address + PDU (253) + CRC

struct RtuTiming {
  std::uint32_t t1_5_us = 750;
  std::uint32_t t3_5_us = 1750;
};

// 11 bits per character: start, 8 data, parity (or a second stop bit), stop.
constexpr RtuTiming rtu_timing(std::uint32_t baud, std::uint32_t bits_per_char = 11) {
  if (baud == 0 || baud > 19200) return {};
  const std::uint32_t char_us = (bits_per_char * 1'000'000u + baud - 1) / baud;
  return {(3 * char_us + 1) / 2, (7 * char_us + 1) / 2};
}

class RtuFramer {
 public:
  explicit constexpr RtuFramer(RtuTiming timing = {}) : timing_(timing) {}

  // One received byte. A byte that comes while a complete frame waits to be taken, or
  // beyond the largest frame, spoils the frame it belongs to (counted as an overrun).
  constexpr void on_byte(std::uint8_t byte, std::uint32_t now_us) {
    if (size_ > 0 && now_us - last_byte_us_ >= timing_.t3_5_us) end_frame();
    if (complete_) {
      ++overruns_;
      return;
    }
    if (size_ > 0 && now_us - last_byte_us_ > timing_.t1_5_us) spoiled_gap_ = true;
    if (size_ == kRtuMaxFrame) {
      spoiled_overrun_ = true;
    } else {
      frame_[size_++] = byte;
    }
    last_byte_us_ = now_us;
  }

  // True when a whole frame (3.5 character times of silence after it) waits in frame().
  constexpr bool poll(std::uint32_t now_us) {
    if (!complete_ && size_ > 0 && now_us - last_byte_us_ >= timing_.t3_5_us) end_frame();
    return complete_;
  }
  const std::uint8_t* frame() const { return frame_; }
  std::size_t size() const { return complete_ ? size_ : 0; }
  // Frees the buffer for the next frame.
  constexpr void take() {
    complete_ = false;
    size_ = 0;
  }

  RtuTiming timing() const { return timing_; }
  std::uint32_t gap_errors() const { return gap_errors_; }
  std::uint32_t overruns() const { return overruns_; }

 private:
  constexpr void end_frame() {
    if (spoiled_gap_ || spoiled_overrun_) {
      gap_errors_ += spoiled_gap_ ? 1u : 0u;
      overruns_ += spoiled_overrun_ ? 1u : 0u;
      size_ = 0;
    } else {
      complete_ = true;
    }
    spoiled_gap_ = false;
    spoiled_overrun_ = false;
  }

  RtuTiming timing_;
  std::uint8_t frame_[kRtuMaxFrame] = {};
  std::size_t size_ = 0;
  std::uint32_t last_byte_us_ = 0;
  bool complete_ = false;
  bool spoiled_gap_ = false;
  bool spoiled_overrun_ = false;
  std::uint32_t gap_errors_ = 0;
  std::uint32_t overruns_ = 0;
};

}  // namespace servopneu::fw::link
