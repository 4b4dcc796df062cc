#pragma once
// Speed from a quantised position by adaptive windowing (end-fit first-order adaptive
// window, Janabi-Sharifi, Hayward and Chen, "Discrete-time adaptive windowing for velocity
// estimation", IEEE Trans. Control Systems Technology 8(6), 2000): the speed is the slope
// from the newest reading back to the oldest one of the longest window whose every reading
// lies within band of that straight line. Why: with a 0.01 mm encoder and a 2 ms tick a
// difference or a fast tracking filter reads each one-count step of a piston that creeps at
// 1 mm/s as a 4-5 mm/s burst; a law that feeds the speed back answers every burst with a
// reverse command, the valve reverses on every count and the seal's force builds until the
// piston lurches. Here one count's step after rest reads as one count over the whole
// window (0.2 mm/s over 25 ticks), while at speed, or where the speed changes, the line
// stops fitting within a few ticks and the window is short: no lag where the piston moves.
// Fixed storage (kCapacity readings), no heap; at most kCapacity^2/2 multiply-adds a tick.
#include <cmath>

namespace servopneu::fw::estimation {

template <typename Real = float>
struct AdaptiveWindowSpeedParams {
  int max_ticks = 0;           // longest window in ticks (0: off, at most kCapacity - 1)
  Real band_counts = Real(1);  // how far a reading may lie off the line, in counts
};

template <typename Real = float>
class AdaptiveWindowSpeed {
 public:
  static constexpr int kCapacity = 64;

  static constexpr bool valid(const AdaptiveWindowSpeedParams<Real>& p) {
    return p.max_ticks >= 0 && p.max_ticks < kCapacity && p.band_counts >= Real(0) &&
           p.band_counts < Real(1e3);
  }

  void reset() { size_ = 0; }

  // The speed at this tick from the reading y_m (m); count_m is the sensor's count, dt_s the
  // tick. Until two readings are stored, and while off, 0.
  Real update(const AdaptiveWindowSpeedParams<Real>& p, Real y_m, Real count_m, Real dt_s) {
    head_ = (head_ + 1) % kCapacity;
    readings_m_[head_] = y_m;
    if (size_ < kCapacity) ++size_;
    window_ticks_ = 0;
    speed_m_s_ = Real(0);
    if (p.max_ticks < 1 || !(dt_s > Real(0)) || size_ < 2) return Real(0);
    const int longest = p.max_ticks < size_ - 1 ? p.max_ticks : size_ - 1;
    // A reading off a straight motion by its quantisation lies less than one count off the
    // line through two others; the margin keeps the float rounding of the readings from
    // splitting a deviation of just under one count (a window of 1 at a constant speed).
    const Real band_m = p.band_counts * count_m * Real(1.001);
    Real rise_m = y_m - back(1);
    int window = 1;
    for (int n = 2; n <= longest; ++n) {
      const Real rise_n_m = y_m - back(n);
      const Real per_tick_m = rise_n_m / Real(n);
      bool fits = true;
      for (int i = 1; i < n && fits; ++i)
        fits = std::fabs(y_m - back(i) - per_tick_m * Real(i)) <= band_m;
      if (!fits) break;
      rise_m = rise_n_m;
      window = n;
    }
    window_ticks_ = window;
    speed_m_s_ = rise_m / (Real(window) * dt_s);
    return speed_m_s_;
  }

  // The window the last speed was taken over, ticks (0 before two readings).
  int window_ticks() const { return window_ticks_; }

  // The last speed if p has the window on, else other_m_s.
  Real or_else(const AdaptiveWindowSpeedParams<Real>& p, Real other_m_s) const {
    return p.max_ticks > 0 ? speed_m_s_ : other_m_s;
  }

 private:
  // The reading n ticks before the newest.
  Real back(int n) const { return readings_m_[(head_ - n + kCapacity) % kCapacity]; }

  Real readings_m_[kCapacity] = {};
  int head_ = 0;
  int size_ = 0;
  int window_ticks_ = 0;
  Real speed_m_s_ = 0;
};

}  // namespace servopneu::fw::estimation
