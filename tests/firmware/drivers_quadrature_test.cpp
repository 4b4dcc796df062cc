// Quadrature decoder on recorded A/B patterns, clean and corrupted.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "firmware/drivers/quadrature_decoder.hpp"

using servopneu::fw::drivers::QuadratureDecoder;

namespace {

// The twin's format: state by count mod 4.
constexpr std::uint8_t kForward[4] = {0b00, 0b10, 0b11, 0b01};

std::uint8_t state_of(std::int32_t count) {
  return kForward[((count % 4) + 4) % 4];
}

struct Result {
  std::int32_t count;
  std::uint32_t illegal;
};

Result decode(const std::vector<std::uint8_t>& pattern) {
  QuadratureDecoder d;
  d.reset(pattern.front());
  for (std::size_t i = 1; i < pattern.size(); ++i) d.on_ab(pattern[i]);
  return {d.count(), d.illegal_transitions()};
}

}  // namespace

TEST(Quadrature, ForwardSequenceCountsUp) {
  const Result r = decode({0b00, 0b10, 0b11, 0b01, 0b00, 0b10, 0b11, 0b01, 0b00});
  EXPECT_EQ(r.count, 8);
  EXPECT_EQ(r.illegal, 0u);
}

TEST(Quadrature, ReverseSequenceCountsDown) {
  const Result r = decode({0b00, 0b01, 0b11, 0b10, 0b00, 0b01, 0b11});
  EXPECT_EQ(r.count, -6);
  EXPECT_EQ(r.illegal, 0u);
}

TEST(Quadrature, ReversalAndRepeatedSamples) {
  // Up 3, two repeated samples (no edge), down 2, up 1.
  const Result r = decode({0b00, 0b10, 0b11, 0b01, 0b01, 0b01, 0b11, 0b10, 0b11});
  EXPECT_EQ(r.count, 2);
  EXPECT_EQ(r.illegal, 0u);
}

TEST(Quadrature, BothLinesChangingIsIllegalAndKeepsTheCount) {
  // 00 -> 11 and 10 -> 01 change both lines: direction unknown.
  const Result r = decode({0b00, 0b10, 0b01, 0b11, 0b00, 0b10});
  // +1 (00->10), illegal (10->01), -1 (01->11), illegal (11->00), +1 (00->10).
  EXPECT_EQ(r.count, 1);
  EXPECT_EQ(r.illegal, 2u);
}

TEST(Quadrature, SkippedStateCountsAsIllegal) {
  // Moving forward but the sample at 11 was missed: 10 -> 01.
  const Result r = decode({0b00, 0b10, 0b01, 0b00, 0b10});
  EXPECT_EQ(r.count, 3);  // +1, illegal (two counts lost), +1, +1
  EXPECT_EQ(r.illegal, 1u);
}

TEST(Quadrature, GlitchOnOneLineCancels) {
  // A spike on A while at rest at 00: 00 -> 10 -> 00, repeated; and a spike on B at 11.
  const Result r = decode({0b00, 0b10, 0b00, 0b10, 0b00, 0b10, 0b11, 0b10, 0b11, 0b01});
  EXPECT_EQ(r.count, 3);
  EXPECT_EQ(r.illegal, 0u);
}

TEST(Quadrature, HighBitsOfTheSampleAreIgnored) {
  const Result r = decode({0b100, 0b110, 0b1111, 0b01});
  EXPECT_EQ(r.count, 3);
}

TEST(Quadrature, RandomWalkIsTrackedExactly) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> step(-1, 1);
  std::int32_t truth = 1000;
  QuadratureDecoder d;
  d.reset(state_of(truth), truth);
  for (int k = 0; k < 100000; ++k) {
    truth += step(rng);
    d.on_ab(state_of(truth));
  }
  EXPECT_EQ(d.count(), truth);
  EXPECT_EQ(d.illegal_transitions(), 0u);
}

TEST(Quadrature, TooFastMotionShowsUpAsIllegalTransitions) {
  // Two counts per sample: every sample is an illegal transition, no count can be trusted.
  QuadratureDecoder d;
  d.reset(state_of(0));
  for (std::int32_t c = 2; c <= 40; c += 2) d.on_ab(state_of(c));
  EXPECT_EQ(d.illegal_transitions(), 20u);
  EXPECT_EQ(d.count(), 0);
}

TEST(Quadrature, ResetStartsAtTheGivenCount) {
  QuadratureDecoder d;
  d.reset(0b11, 2);
  EXPECT_EQ(d.on_ab(0b01), 1);
  EXPECT_EQ(d.on_ab(0b01), 0);
  EXPECT_EQ(d.on_ab(0b11), -1);
  EXPECT_EQ(d.count(), 2);
}
