#pragma once
// The lockstep sensor link between a board running the unit and a physics twin on a host
// (targets/cortex-m4: the image on its second UART; tests/firmware/rtu_twin_bridge.cpp:
// the twin). It carries exactly what firmware/hal.hpp delivers and takes, one frame each
// way per tick, so that the unit on the board sees the twin's sensors as it would see the
// real ones, and the twin moves on the board's valve command:
//   host -> board  'S'  one tick's readings: micros(), quadrature count and illegal
//                       transitions, SSI frame (or none), pressure ADC codes (or none)
//   board -> host  'A'  after that tick: cycle, DAC code, on/off mask, statusword, the
//                       valve command and the estimate (float bits), and the PLC objects'
//                       register image the tick ran with (for the host's copy of the unit)
//   host -> board  'P'  a parameter blob to load (parameter_blob.hpp); answered by 'p'
//   host -> board  'E'  end; answered by 'e' with the board's figures, then the board stops
// Every frame: 0xA5, type, body (fixed size per type; 'P' has a u16 length first),
// CRC-16/MODBUS of type and body; little-endian. No heap: the receiver has one buffer.
#include <cstddef>
#include <cstdint>

#include "firmware/link/crc16.hpp"
#include "firmware/unit/plc/register_access.hpp"

namespace servopneu::fw::link::twin {

inline constexpr std::uint8_t kSync = 0xA5;
inline constexpr std::uint8_t kSensors = 'S';
inline constexpr std::uint8_t kActuators = 'A';
inline constexpr std::uint8_t kParameters = 'P';
inline constexpr std::uint8_t kParametersDone = 'p';
inline constexpr std::uint8_t kEnd = 'E';
inline constexpr std::uint8_t kEndFigures = 'e';
inline constexpr std::size_t kPlcRegisters = unit::regs::kHoldingPlcCount;  // the PLC objects
inline constexpr std::size_t kMaxBody = 8192;  // the largest parameter blob and its length

struct Sensors {
  std::uint32_t time_us = 0;
  std::int32_t quadrature_count = 0;
  std::uint32_t quadrature_illegal = 0;
  bool ssi_ok = false;
  std::uint32_t ssi_raw = 0;
  bool has_pressures = false;
  std::uint16_t pa_code = 0;
  std::uint16_t pb_code = 0;
};

struct Actuators {
  std::uint32_t cycle = 0;
  std::uint16_t dac_code = 0;
  std::uint8_t onoff_mask = 0;
  std::uint16_t statusword = 0;
  std::uint32_t u_bits = 0;      // the valve command after the limits (float bits)
  std::uint32_t y_est_bits = 0;  // the estimated position (float bits)
  std::uint16_t plc[kPlcRegisters] = {};
};

// The board's figures at the end of a run.
struct Figures {
  std::uint32_t ticks = 0;
  std::uint32_t stack_high_water_bytes = 0;
  std::uint32_t tick_cycles_max = 0;   // SysTick cycles of unit.tick, worst
  std::uint32_t tick_cycles_mean = 0;  // and mean
  std::uint32_t serve_cycles_max = 0;  // of serving one Modbus frame, worst
  std::uint32_t frames_served = 0;     // RTU frames answered
  std::uint32_t crc_errors = 0;        // RTU frames dropped on their CRC
  std::uint32_t gap_errors = 0;        // RTU frames spoiled by a gap of 1.5 characters
  std::uint32_t overruns = 0;          // RTU bytes lost
};

inline constexpr std::size_t kSensorsBody = 4 + 4 + 4 + 1 + 4 + 2 + 2;
inline constexpr std::size_t kActuatorsBody = 4 + 2 + 1 + 2 + 4 + 4 + 2 * kPlcRegisters;
inline constexpr std::size_t kFiguresBody = 9 * 4;

namespace detail {
constexpr void put16(std::uint8_t*& p, std::uint16_t v) {
  *p++ = static_cast<std::uint8_t>(v);
  *p++ = static_cast<std::uint8_t>(v >> 8);
}
constexpr void put32(std::uint8_t*& p, std::uint32_t v) {
  put16(p, static_cast<std::uint16_t>(v));
  put16(p, static_cast<std::uint16_t>(v >> 16));
}
constexpr std::uint16_t get16(const std::uint8_t*& p) {
  const auto v = static_cast<std::uint16_t>(p[0] | (p[1] << 8));
  p += 2;
  return v;
}
constexpr std::uint32_t get32(const std::uint8_t*& p) {
  const std::uint32_t lo = get16(p);
  return lo | (std::uint32_t{get16(p)} << 16);
}
}  // namespace detail

// Body size of a frame type; 0 for 'P' (its length comes in the frame) and unknown types.
constexpr std::size_t body_size(std::uint8_t type) {
  switch (type) {
    case kSensors:
      return kSensorsBody;
    case kActuators:
      return kActuatorsBody;
    case kParametersDone:
      return 1;
    case kEndFigures:
      return kFiguresBody;
    default:
      return 0;
  }
}
constexpr bool known_type(std::uint8_t type) {
  return type == kSensors || type == kActuators || type == kParameters || type == kParametersDone ||
         type == kEnd || type == kEndFigures;
}

// Writes a frame of `type` around `body` into `out` (body + 4 bytes); returns its size.
constexpr std::size_t frame(std::uint8_t type, const std::uint8_t* body, std::size_t size,
                            std::uint8_t* out) {
  out[0] = kSync;
  out[1] = type;
  for (std::size_t i = 0; i < size; ++i) out[2 + i] = body[i];
  const std::uint16_t crc = crc16_modbus(out + 1, size + 1);
  out[2 + size] = static_cast<std::uint8_t>(crc);
  out[3 + size] = static_cast<std::uint8_t>(crc >> 8);
  return size + 4;
}

constexpr void encode(const Sensors& s, std::uint8_t* body) {
  std::uint8_t* p = body;
  detail::put32(p, s.time_us);
  detail::put32(p, static_cast<std::uint32_t>(s.quadrature_count));
  detail::put32(p, s.quadrature_illegal);
  *p++ = static_cast<std::uint8_t>((s.ssi_ok ? 1u : 0u) | (s.has_pressures ? 2u : 0u));
  detail::put32(p, s.ssi_raw);
  detail::put16(p, s.pa_code);
  detail::put16(p, s.pb_code);
}
constexpr Sensors decode_sensors(const std::uint8_t* body) {
  const std::uint8_t* p = body;
  Sensors s;
  s.time_us = detail::get32(p);
  s.quadrature_count = static_cast<std::int32_t>(detail::get32(p));
  s.quadrature_illegal = detail::get32(p);
  const std::uint8_t flags = *p++;
  s.ssi_ok = (flags & 1u) != 0;
  s.has_pressures = (flags & 2u) != 0;
  s.ssi_raw = detail::get32(p);
  s.pa_code = detail::get16(p);
  s.pb_code = detail::get16(p);
  return s;
}

constexpr void encode(const Actuators& a, std::uint8_t* body) {
  std::uint8_t* p = body;
  detail::put32(p, a.cycle);
  detail::put16(p, a.dac_code);
  *p++ = a.onoff_mask;
  detail::put16(p, a.statusword);
  detail::put32(p, a.u_bits);
  detail::put32(p, a.y_est_bits);
  for (std::uint16_t r : a.plc) detail::put16(p, r);
}
constexpr Actuators decode_actuators(const std::uint8_t* body) {
  const std::uint8_t* p = body;
  Actuators a;
  a.cycle = detail::get32(p);
  a.dac_code = detail::get16(p);
  a.onoff_mask = *p++;
  a.statusword = detail::get16(p);
  a.u_bits = detail::get32(p);
  a.y_est_bits = detail::get32(p);
  for (std::uint16_t& r : a.plc) r = detail::get16(p);
  return a;
}

constexpr void encode(const Figures& f, std::uint8_t* body) {
  std::uint8_t* p = body;
  const std::uint32_t values[] = {f.ticks,
                                  f.stack_high_water_bytes,
                                  f.tick_cycles_max,
                                  f.tick_cycles_mean,
                                  f.serve_cycles_max,
                                  f.frames_served,
                                  f.crc_errors,
                                  f.gap_errors,
                                  f.overruns};
  for (std::uint32_t v : values) detail::put32(p, v);
}
constexpr Figures decode_figures(const std::uint8_t* body) {
  const std::uint8_t* p = body;
  Figures f;
  std::uint32_t* const values[] = {&f.ticks,
                                   &f.stack_high_water_bytes,
                                   &f.tick_cycles_max,
                                   &f.tick_cycles_mean,
                                   &f.serve_cycles_max,
                                   &f.frames_served,
                                   &f.crc_errors,
                                   &f.gap_errors,
                                   &f.overruns};
  for (std::uint32_t* v : values) *v = detail::get32(p);
  return f;
}

// Byte-wise receiver: hunts for the sync byte, takes the type, the body (the length first
// for 'P'), checks the CRC. A frame with a bad CRC or an unknown type is dropped and the
// hunt starts again (counted in errors()).
class Receiver {
 public:
  // True when a whole frame has arrived: type(), body() and size() hold it until the next byte.
  constexpr bool on_byte(std::uint8_t b) {
    switch (state_) {
      case State::sync:
        if (b == kSync) state_ = State::type;
        return false;
      case State::type:
        if (!known_type(b)) return drop();
        type_ = b;
        got_ = 0;
        crc_got_ = 0;
        need_ = twin::body_size(b);
        state_ = b == kParameters ? State::length : (need_ == 0 ? State::crc : State::body);
        return false;
      case State::length:
        body_[got_++] = b;
        if (got_ == 2) {
          need_ = static_cast<std::size_t>(body_[0] | (body_[1] << 8)) + 2;
          if (need_ > kMaxBody) return drop();
          state_ = need_ == 2 ? State::crc : State::body;
        }
        return false;
      case State::body:
        body_[got_++] = b;
        if (got_ == need_) state_ = State::crc;
        return false;
      case State::crc:
        crc_[crc_got_++] = b;
        if (crc_got_ < 2) return false;
        state_ = State::sync;
        if (crc_ok()) return true;
        ++errors_;
        return false;
    }
    return false;
  }
  std::uint8_t type() const { return type_; }
  const std::uint8_t* body() const { return body_; }
  std::size_t size() const { return need_; }
  std::uint32_t errors() const { return errors_; }

 private:
  enum class State : std::uint8_t { sync, type, length, body, crc };
  constexpr bool drop() {
    ++errors_;
    state_ = State::sync;
    return false;
  }
  constexpr bool crc_ok() const {
    // Over the type and the body, as frame() computes it.
    const std::uint16_t crc = crc16_modbus(body_, need_, crc16_modbus(&type_, 1));
    return crc_[0] == static_cast<std::uint8_t>(crc) &&
           crc_[1] == static_cast<std::uint8_t>(crc >> 8);
  }

  State state_ = State::sync;
  std::uint8_t type_ = 0;
  std::uint8_t body_[kMaxBody] = {};
  std::size_t need_ = 0;
  std::size_t got_ = 0;
  std::uint8_t crc_[2] = {};
  std::size_t crc_got_ = 0;
  std::uint32_t errors_ = 0;
};

}  // namespace servopneu::fw::link::twin
