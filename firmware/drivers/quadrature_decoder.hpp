#pragma once
// 4x quadrature decoder fed one A/B sample at a time (edge interrupt or polled timer),
// ab = (A << 1) | B. The forward sequence, count rising with x, is
//   00 -> 10 -> 11 -> 01 -> 00   (the twin's format, docs/twin.md "Sensors"),
// so each sample maps to a phase 0..3 and the phase difference mod 4 is the step:
// 1 = +1, 3 = -1, 0 = no edge, 2 = both lines changed at once. The last one is illegal
// (an edge was missed or the lines glitched): the direction is unknown, so the count is
// kept and the event counted as a sensor error for the unit's fault logic.
#include <cstdint>

namespace servopneu::fw::drivers {

class QuadratureDecoder {
 public:
  // Phase of each AB state in the forward sequence.
  static constexpr std::uint8_t phase_of(std::uint8_t ab) {
    constexpr std::uint8_t kPhase[4] = {0, 3, 1, 2};  // 00, 01, 10, 11
    return kPhase[ab & 0x3u];
  }

  // Starts at a known count and line state (power-up, homing).
  void reset(std::uint8_t ab, std::int32_t count = 0) {
    phase_ = phase_of(ab);
    count_ = count;
    illegal_ = 0;
  }

  // Returns the count step of this sample: +1, -1 or 0 (also 0 on an illegal one).
  std::int32_t on_ab(std::uint8_t ab) {
    const std::uint8_t phase = phase_of(ab);
    const std::uint8_t diff = static_cast<std::uint8_t>((phase - phase_) & 0x3u);
    phase_ = phase;
    switch (diff) {
      case 1:
        ++count_;
        return 1;
      case 3:
        --count_;
        return -1;
      case 2:
        ++illegal_;
        return 0;
      default:
        return 0;
    }
  }

  std::int32_t count() const { return count_; }
  std::uint32_t illegal_transitions() const { return illegal_; }

 private:
  std::uint8_t phase_ = 0;
  std::int32_t count_ = 0;
  std::uint32_t illegal_ = 0;
};

}  // namespace servopneu::fw::drivers
