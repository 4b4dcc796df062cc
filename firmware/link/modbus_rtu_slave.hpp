#pragma once
// A Modbus RTU slave on the unit's own UART (Modbus over serial line V1.02): the framer
// ends frames by silence, the CRC-16 is checked, frames for another address are ignored,
// broadcasts (address 0) are carried out without a reply (and may not change parameters:
// RequestOrigin::plc_broadcast), the rest is served from the register map (modbus_pdu.hpp)
// and the reply frame, CRC appended, is handed back for the UART to send.
//
//   ModbusRtuSlave<Unit> slave({.address = 1, .baud = 19200});
//   on each received byte:  slave.on_byte(byte, micros());
//   in the main loop:       if (std::size_t n = slave.poll(unit, micros())) send(slave.reply(), n);
//
// Frames are served between ticks, on the main loop, never inside the tick.
#include <cstddef>
#include <cstdint>

#include "firmware/link/crc16.hpp"
#include "firmware/link/modbus_pdu.hpp"
#include "firmware/link/rtu_framer.hpp"

namespace servopneu::fw::link {

inline constexpr std::uint8_t kBroadcastAddress = 0;

struct RtuSlaveConfig {
  std::uint8_t address = 1;  // 1..247
  std::uint32_t baud = 19200;
  std::uint32_t bits_per_char = 11;  // 8E1 or 8N2, as the specification requires
};

// What the line brought, for diagnosis (the input registers do not carry these yet).
struct RtuCounters {
  std::uint32_t served = 0;         // frames for this address answered (normal or exception)
  std::uint32_t exceptions = 0;     // of those, exception replies
  std::uint32_t broadcasts = 0;     // broadcast frames carried out
  std::uint32_t other_address = 0;  // valid frames for another slave
  std::uint32_t crc_errors = 0;
  std::uint32_t gap_errors = 0;  // a silence of more than 1.5 characters inside a frame
  std::uint32_t overruns = 0;
};

template <typename Unit>
class ModbusRtuSlave {
 public:
  explicit ModbusRtuSlave(RtuSlaveConfig config = {})
      : address_(config.address), framer_(rtu_timing(config.baud, config.bits_per_char)) {}

  void on_byte(std::uint8_t byte, std::uint32_t now_us) { framer_.on_byte(byte, now_us); }

  // Serves a frame that has ended; returns the length of the reply in reply() (0: none).
  std::size_t poll(Unit& unit, std::uint32_t now_us) {
    if (!framer_.poll(now_us)) return 0;
    const std::size_t n = handle(unit, framer_.frame(), framer_.size());
    framer_.take();
    return n;
  }

  const std::uint8_t* reply() const { return reply_; }
  std::uint8_t address() const { return address_; }
  RtuCounters counters() const {
    RtuCounters c = counters_;
    c.gap_errors = framer_.gap_errors();
    c.overruns = framer_.overruns();
    return c;
  }

 private:
  std::size_t handle(Unit& unit, const std::uint8_t* frame, std::size_t size) {
    if (size < 4) {  // address, function, CRC at least
      ++counters_.crc_errors;
      return 0;
    }
    const std::uint16_t crc = crc16_modbus(frame, size - 2);
    if (frame[size - 2] != static_cast<std::uint8_t>(crc) ||
        frame[size - 1] != static_cast<std::uint8_t>(crc >> 8)) {
      ++counters_.crc_errors;  // never answered: the master times out and repeats
      return 0;
    }
    const std::uint8_t to = frame[0];
    if (to != address_ && to != kBroadcastAddress) {
      ++counters_.other_address;
      return 0;
    }
    const bool broadcast = to == kBroadcastAddress;
    const std::uint8_t function = frame[1];
    // Reads make no sense without a reply; a broadcast read is dropped unexecuted.
    if (broadcast && function != kWriteSingle && function != kWriteMultiple) return 0;
    ModbusException exception = ModbusException::none;
    const std::size_t pdu_size =
        serve_pdu(unit, frame + 1, size - 3, reply_ + 1,
                  broadcast ? RequestOrigin::plc_broadcast : RequestOrigin::plc, exception);
    if (broadcast) {
      ++counters_.broadcasts;
      return 0;
    }
    ++counters_.served;
    if (exception != ModbusException::none) ++counters_.exceptions;
    reply_[0] = address_;
    const std::uint16_t reply_crc = crc16_modbus(reply_, pdu_size + 1);
    reply_[pdu_size + 1] = static_cast<std::uint8_t>(reply_crc);
    reply_[pdu_size + 2] = static_cast<std::uint8_t>(reply_crc >> 8);
    return pdu_size + 3;
  }

  std::uint8_t address_;
  RtuFramer framer_;
  std::uint8_t reply_[kRtuMaxFrame] = {};
  RtuCounters counters_{};
};

}  // namespace servopneu::fw::link
