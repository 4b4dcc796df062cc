// SSI frames of the absolute transducer: Gray decoding and every rejection path.
#include <gtest/gtest.h>

#include <cstdint>

#include "firmware/drivers/gray_code.hpp"
#include "firmware/drivers/ssi_reader.hpp"

namespace dr = servopneu::fw::drivers;
using dr::SsiStatus;

namespace {

std::uint32_t frame(std::uint32_t count, bool alarm = false) {
  return (dr::binary_to_gray(count) << 1) | (alarm ? 1u : 0u);
}

// A Hal that replays a recorded sequence of (got, raw) frames.
class ReplayHal final : public servopneu::fw::Hal {
 public:
  struct Frame {
    bool got;
    std::uint32_t raw;
  };
  ReplayHal(const Frame* frames, int n) : frames_(frames), n_(n) {}
  std::uint32_t micros() const override { return 0; }
  std::int32_t quadrature_count() const override { return 0; }
  std::uint32_t quadrature_illegal_transitions() const override { return 0; }
  bool ssi_read_frame(std::uint32_t& raw) override {
    const Frame f = frames_[i_ < n_ ? i_ : n_ - 1];
    ++i_;
    raw = f.raw;
    return f.got;
  }
  bool read_pressure_adc(std::uint16_t&, std::uint16_t&) override { return false; }
  void write_valve_dac(std::uint16_t) override {}
  void write_onoff_valves(std::uint8_t) override {}

 private:
  const Frame* frames_;
  int n_;
  int i_ = 0;
};

}  // namespace

TEST(Gray, KnownCodesAndRoundTrip) {
  EXPECT_EQ(dr::gray_to_binary(0x0u), 0u);
  EXPECT_EQ(dr::gray_to_binary(0x1u), 1u);
  EXPECT_EQ(dr::gray_to_binary(0x3u), 2u);
  EXPECT_EQ(dr::gray_to_binary(0x2u), 3u);
  EXPECT_EQ(dr::gray_to_binary(0x11360u), 123456u);  // worked by hand: 123456 ^ (123456 >> 1)
  EXPECT_EQ(dr::gray_to_binary(0x800000u), 0xFFFFFFu);
  for (std::uint32_t c = 0; c < (1u << 24); c += 4099) {
    ASSERT_EQ(dr::gray_to_binary(dr::binary_to_gray(c)), c);
    // Neighbouring counts differ in one Gray bit.
    const std::uint32_t d = dr::binary_to_gray(c) ^ dr::binary_to_gray(c + 1);
    ASSERT_EQ(d & (d - 1), 0u);
  }
}

TEST(Ssi, RecordedFrameDecodes) {
  dr::SsiReader r;
  const auto got = r.decode(true, 0x226C0u);  // 123456 um, alarm clear
  EXPECT_EQ(got.status, SsiStatus::ok);
  EXPECT_EQ(got.count, 123456);
  EXPECT_EQ(r.frames_ok(), 1u);
}

TEST(Ssi, EveryRejectionKeepsTheLastPositionAndIsCounted) {
  dr::SsiConfig cfg;
  cfg.min_count = 1000;
  cfg.max_count = 300000;
  cfg.max_jump_counts_per_tick = 2000;
  dr::SsiReader r(cfg);
  ASSERT_EQ(r.decode(true, frame(50000)).status, SsiStatus::ok);
  struct Case {
    bool got;
    std::uint32_t raw;
    SsiStatus want;
  } cases[] = {
      {false, 0, SsiStatus::no_frame},
      {true, 0x1FFFFFFu, SsiStatus::stuck_high},
      {true, 0xFFFFFFFFu, SsiStatus::stuck_high},  // the hal clocked 32 ones
      {true, frame(50001) | (1u << 25), SsiStatus::bad_frame},
      {true, frame(50001) | (1u << 31), SsiStatus::bad_frame},
      {true, frame(50001, true), SsiStatus::alarm},
      {true, frame(999), SsiStatus::out_of_range},
      {true, frame(300001), SsiStatus::out_of_range},
      // A Gray frame with one bit flipped (Gray bit 13 = frame bit 14): a valid code in
      // range, 64686 um, 14.7 mm away.
      {true, frame(50001) ^ (1u << 14), SsiStatus::implausible_jump},
      // The top Gray bit flipped: beyond the configured range.
      {true, frame(50001) ^ (1u << 24), SsiStatus::out_of_range},
  };
  for (const Case& c : cases) {
    // Ticks without a good frame widen the jump allowance; restart from a good frame.
    ASSERT_EQ(r.decode(true, frame(50000)).status, SsiStatus::ok);
    const auto got = r.decode(c.got, c.raw);
    EXPECT_EQ(got.status, c.want) << dr::name(c.want);
    EXPECT_EQ(got.count, 50000) << dr::name(c.want);
  }
  EXPECT_EQ(r.errors(SsiStatus::no_frame), 1u);
  EXPECT_EQ(r.errors(SsiStatus::stuck_high), 2u);
  EXPECT_EQ(r.errors(SsiStatus::bad_frame), 2u);
  EXPECT_EQ(r.errors(SsiStatus::alarm), 1u);
  EXPECT_EQ(r.errors(SsiStatus::out_of_range), 3u);
  EXPECT_EQ(r.errors(SsiStatus::implausible_jump), 1u);
  EXPECT_EQ(r.total_errors(), 10u);
}

TEST(Ssi, JumpAllowanceGrowsWithLostFramesOnly) {
  dr::SsiConfig cfg;
  cfg.max_jump_counts_per_tick = 100;
  dr::SsiReader r(cfg);
  ASSERT_EQ(r.decode(true, frame(10000)).status, SsiStatus::ok);
  EXPECT_EQ(r.decode(true, frame(10100)).status, SsiStatus::ok);  // exactly the limit
  EXPECT_EQ(r.decode(true, frame(10201)).status, SsiStatus::implausible_jump);
  // Two ticks lost (the jump one and a missing frame): three ticks of allowance.
  EXPECT_EQ(r.decode(false, 0).status, SsiStatus::no_frame);
  EXPECT_EQ(r.consecutive_errors(), 2u);
  EXPECT_EQ(r.decode(true, frame(10400)).status, SsiStatus::ok);
  EXPECT_EQ(r.consecutive_errors(), 0u);
  EXPECT_EQ(r.decode(true, frame(10301)).status, SsiStatus::ok);
  EXPECT_EQ(r.decode(true, frame(10100)).status, SsiStatus::implausible_jump);
}

TEST(Ssi, FirstFrameAfterResetSkipsTheJumpCheck) {
  dr::SsiReader r;
  ASSERT_EQ(r.decode(true, frame(10)).status, SsiStatus::ok);
  EXPECT_EQ(r.decode(true, frame(9000000)).status, SsiStatus::implausible_jump);
  r.reset();
  EXPECT_FALSE(r.has_position());
  EXPECT_EQ(r.decode(true, frame(9000000)).status, SsiStatus::ok);
}

TEST(Ssi, ReadsThroughTheHal) {
  const ReplayHal::Frame rec[] = {{true, 0x226C0u},
                                  {true, 0x1FFFFFFu},
                                  {false, 0},
                                  {true, frame(123457)},
                                  {true, frame(123458, true)}};
  ReplayHal hal(rec, 5);
  dr::SsiReader r;
  const SsiStatus want[] = {SsiStatus::ok, SsiStatus::stuck_high, SsiStatus::no_frame,
                            SsiStatus::ok, SsiStatus::alarm};
  const std::int32_t counts[] = {123456, 123456, 123456, 123457, 123457};
  for (int i = 0; i < 5; ++i) {
    const auto got = r.read(hal);
    EXPECT_EQ(got.status, want[i]) << i;
    EXPECT_EQ(got.count, counts[i]) << i;
  }
}
