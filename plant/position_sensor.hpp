#pragma once
// The position sensors of the thesis's hardware, producing exactly what the firmware drivers
// read:
//  - IncrementalEncoder (LINIMIK MSA 320 class, 0.01 mm): count = floor(x/res) and the
//    quadrature lines, state(count mod 4) = A<<1|B = {0b00, 0b10, 0b11, 0b01}; the sequence
//    of line states of one period, one per count change, for a 4x decoder fed edge by edge.
//  - FineIncrementalEncoder (4 um / 1024): the interpolator's integer count, no edges.
//  - SsiTransducer (Balluff BTL-S101 class, 0.001 mm): a 25-bit frame in a uint32, bits
//    24..1 the Gray code of round(x/res), bit 0 the alarm bit; it shows the position of
//    latency_s earlier; faults can be injected.
// Noise is optional and seeded (reproducible).
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include "plant/axis_params.hpp"
#include "plant/position_sample.hpp"

namespace servopneu::plant {

// Quadrature line state A<<1|B of a count; the count rises with x.
std::uint8_t quadrature_state(std::int64_t count);
std::uint32_t gray_encode(std::uint32_t value);
std::uint32_t gray_decode(std::uint32_t gray);

// Seeded Gaussian position noise (RMS 0 = none).
class PositionNoise {
 public:
  PositionNoise(double rms_m, unsigned seed) : rms_m_(rms_m), engine_(seed) {}
  double apply(double x_m);

 private:
  double rms_m_;
  std::mt19937 engine_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

class IncrementalEncoder {
 public:
  // Line states kept per period before the oldest are dropped (0.6 m/s * 2 ms / 10 um =
  // 120 per 2 ms tick; the reserve covers 68 m/s).
  static constexpr std::size_t kMaxTransitions = 1 << 14;

  IncrementalEncoder(double resolution_m, double noise_rms_m, unsigned seed);
  explicit IncrementalEncoder(const SensorParams& params);

  // Count at x, no transitions (power-up at a known position).
  void reset(double x_m);
  // Follows the trajectory of one period (e.g. AxisModel::substep_positions()). A jump of
  // several counts between two samples emits every intermediate state, in order.
  void update(std::span<const PositionSample> samples);
  std::int64_t count() const { return count_; }
  std::uint8_t line_state() const { return quadrature_state(count_); }
  // Line states after each count change during the last update(), oldest first.
  std::span<const std::uint8_t> transitions() const { return transitions_; }
  // Count changes that did not fit into transitions() during the last update().
  std::size_t dropped_transitions() const { return dropped_; }
  double resolution_m() const { return resolution_m_; }

 private:
  std::int64_t quantize(double x_m) const;

  double resolution_m_;
  PositionNoise noise_;
  std::int64_t count_ = 0;
  std::vector<std::uint8_t> transitions_;
  std::size_t dropped_ = 0;
};

class FineIncrementalEncoder {
 public:
  FineIncrementalEncoder(double resolution_m, double noise_rms_m, unsigned seed);
  explicit FineIncrementalEncoder(const SensorParams& params);

  void reset(double x_m);
  // The interpolator counter follows the last sample of the period.
  void update(std::span<const PositionSample> samples);
  std::int64_t count() const { return count_; }
  double resolution_m() const { return resolution_m_; }

 private:
  double resolution_m_;
  PositionNoise noise_;
  std::int64_t count_ = 0;
};

enum class SsiFault {
  none,
  stuck_line,  // the data line stays high: every bit 1 (0x1FFFFFF for 24 bits)
  dead_line,   // no frame at all (transducer unplugged, broken clock line)
  alarm,       // a valid position frame with the alarm bit set (magnet lost, overrange)
};

class SsiTransducer {
 public:
  static constexpr std::size_t kHistory = 4096;  // trajectory samples kept for the latency

  SsiTransducer(double resolution_m, double latency_s, int position_bits, double noise_rms_m,
                unsigned seed);
  explicit SsiTransducer(const SensorParams& params);

  void reset(double t_s, double x_m);
  void update(std::span<const PositionSample> samples);
  // The frame a read at t_s returns: the position at t_s - latency (linear between samples).
  std::optional<std::uint32_t> read_frame(double t_s);
  void set_fault(SsiFault fault) { fault_ = fault; }
  SsiFault fault() const { return fault_; }

  // round(x/res), clamped to 0 .. 2^bits - 1 (unsigned).
  std::uint32_t position_count(double x_m) const;
  // (gray(count) << 1) | alarm.
  std::uint32_t make_frame(std::uint32_t count, bool alarm) const;
  std::uint32_t all_ones_frame() const { return (1U << (position_bits_ + 1)) - 1U; }
  double position_at(double t_s) const;

 private:
  double resolution_m_;
  double latency_s_;
  int position_bits_;
  PositionNoise noise_;
  SsiFault fault_ = SsiFault::none;
  std::array<PositionSample, kHistory> history_{};
  std::size_t head_ = 0;   // index of the newest sample
  std::size_t count_ = 0;  // samples held
};

}  // namespace servopneu::plant
