#include "plant/position_sensor.hpp"

#include <algorithm>
#include <cmath>

namespace servopneu::plant {

std::uint8_t quadrature_state(std::int64_t count) {
  static constexpr std::uint8_t kStates[4] = {0b00, 0b10, 0b11, 0b01};
  return kStates[((count % 4) + 4) % 4];
}

std::uint32_t gray_encode(std::uint32_t value) {
  return value ^ (value >> 1);
}

std::uint32_t gray_decode(std::uint32_t gray) {
  std::uint32_t value = gray;
  for (std::uint32_t shift = 1; shift < 32; shift <<= 1) value ^= value >> shift;
  return value;
}

double PositionNoise::apply(double x_m) {
  return rms_m_ > 0.0 ? x_m + rms_m_ * normal_(engine_) : x_m;
}

IncrementalEncoder::IncrementalEncoder(double resolution_m, double noise_rms_m, unsigned seed)
    : resolution_m_(resolution_m), noise_(noise_rms_m, seed) {
  transitions_.reserve(kMaxTransitions);
}

IncrementalEncoder::IncrementalEncoder(const SensorParams& params)
    : IncrementalEncoder(params.incremental_resolution_m, params.position_noise_m, params.seed) {}

std::int64_t IncrementalEncoder::quantize(double x_m) const {
  return static_cast<std::int64_t>(std::floor(x_m / resolution_m_));
}

void IncrementalEncoder::reset(double x_m) {
  count_ = quantize(x_m);
  transitions_.clear();
  dropped_ = 0;
}

void IncrementalEncoder::update(std::span<const PositionSample> samples) {
  // A copied encoder starts with only the capacity its transitions needed: restore it once.
  if (transitions_.capacity() < kMaxTransitions) transitions_.reserve(kMaxTransitions);
  transitions_.clear();
  dropped_ = 0;
  for (const PositionSample& sample : samples) {
    const std::int64_t target = quantize(noise_.apply(sample.x_m));
    const std::int64_t step = target > count_ ? 1 : -1;
    while (count_ != target) {
      count_ += step;
      if (transitions_.size() < kMaxTransitions) {
        transitions_.push_back(quadrature_state(count_));
      } else {
        ++dropped_;
      }
    }
  }
}

FineIncrementalEncoder::FineIncrementalEncoder(double resolution_m, double noise_rms_m,
                                               unsigned seed)
    : resolution_m_(resolution_m), noise_(noise_rms_m, seed) {}

FineIncrementalEncoder::FineIncrementalEncoder(const SensorParams& params)
    : FineIncrementalEncoder(params.fine_resolution_m, params.position_noise_m, params.seed) {}

void FineIncrementalEncoder::reset(double x_m) {
  count_ = static_cast<std::int64_t>(std::floor(x_m / resolution_m_));
}

void FineIncrementalEncoder::update(std::span<const PositionSample> samples) {
  if (samples.empty()) return;
  count_ = static_cast<std::int64_t>(std::floor(noise_.apply(samples.back().x_m) / resolution_m_));
}

SsiTransducer::SsiTransducer(double resolution_m, double latency_s, int position_bits,
                             double noise_rms_m, unsigned seed)
    : resolution_m_(resolution_m),
      latency_s_(std::max(latency_s, 0.0)),
      position_bits_(std::clamp(position_bits, 1, 31)),
      noise_(noise_rms_m, seed) {}

SsiTransducer::SsiTransducer(const SensorParams& params)
    : SsiTransducer(params.absolute_resolution_m, params.absolute_latency_s, params.ssi_bits,
                    params.position_noise_m, params.seed) {}

void SsiTransducer::reset(double t_s, double x_m) {
  head_ = 0;
  count_ = 1;
  history_[0] = PositionSample{t_s, x_m};
}

void SsiTransducer::update(std::span<const PositionSample> samples) {
  for (const PositionSample& sample : samples) {
    if (count_ > 0 && sample.time_s <= history_[head_].time_s) {
      if (sample.time_s == history_[head_].time_s) history_[head_] = sample;
      continue;  // the period's first sample repeats the previous period's last
    }
    head_ = (head_ + 1) % kHistory;
    history_[head_] = sample;
    count_ = std::min(count_ + 1, kHistory);
  }
}

double SsiTransducer::position_at(double t_s) const {
  if (count_ == 0) return 0.0;
  // Walk back from the newest sample to the pair that brackets t_s.
  std::size_t newer = head_;
  for (std::size_t k = 1; k < count_; ++k) {
    const std::size_t older = (head_ + kHistory - k) % kHistory;
    if (history_[older].time_s <= t_s) {
      const PositionSample& a = history_[older];
      const PositionSample& b = history_[newer];
      const double span_s = b.time_s - a.time_s;
      const double w = span_s > 0.0 ? std::clamp((t_s - a.time_s) / span_s, 0.0, 1.0) : 1.0;
      return a.x_m + w * (b.x_m - a.x_m);
    }
    newer = older;
  }
  return history_[newer].x_m;  // older than the history: the oldest known position
}

std::uint32_t SsiTransducer::position_count(double x_m) const {
  const double max_count = static_cast<double>((1U << position_bits_) - 1U);
  return static_cast<std::uint32_t>(std::clamp(std::round(x_m / resolution_m_), 0.0, max_count));
}

std::uint32_t SsiTransducer::make_frame(std::uint32_t count, bool alarm) const {
  const std::uint32_t mask = (1U << position_bits_) - 1U;
  return (gray_encode(count & mask) << 1) | (alarm ? 1U : 0U);
}

std::optional<std::uint32_t> SsiTransducer::read_frame(double t_s) {
  if (fault_ == SsiFault::dead_line) return std::nullopt;
  if (fault_ == SsiFault::stuck_line) return all_ones_frame();
  const double x_m = noise_.apply(position_at(t_s - latency_s_));
  return make_frame(position_count(x_m), fault_ == SsiFault::alarm);
}

}  // namespace servopneu::plant
