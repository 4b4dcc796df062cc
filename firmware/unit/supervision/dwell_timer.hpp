#pragma once
// "Condition held continuously for at least T": the one timing rule behind the exact-stop
// window time, the following-error timeout, the communication watchdog and the sensor and
// pressure monitors. Time comes in as elapsed microseconds per tick, so the rule is the
// same on the offline runner (nominal 2 ms), the real-time twin and a board.
#include <cstdint>
#include <limits>

namespace servopneu::fw::unit {

class DwellTimer {
 public:
  // Returns true once `condition` has held for `duration_us` (at once when duration is 0).
  bool update(bool condition, std::uint32_t elapsed_us, std::uint32_t duration_us) {
    if (!condition) {
      held_us_ = 0;
      return false;
    }
    constexpr std::uint32_t kMax = std::numeric_limits<std::uint32_t>::max();
    held_us_ = (kMax - held_us_ < elapsed_us) ? kMax : held_us_ + elapsed_us;
    return held_us_ >= duration_us;
  }
  void reset() { held_us_ = 0; }
  std::uint32_t held_us() const { return held_us_; }

 private:
  std::uint32_t held_us_ = 0;
};

}  // namespace servopneu::fw::unit
