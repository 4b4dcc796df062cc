#pragma once
// The image's parameter store: a reserved RAM area (.noinit, which the startup neither
// copies nor zeroes, so it survives a reset that keeps power, qemu's system reset
// included). Chosen because qemu's netduinoplus2 models the flash as ROM without the flash
// interface (no erase, no program); a board keeps the same interface on a flash sector
// (STM32F405 sector 11, 128 KiB at 0x080E0000: erase, then program the record).
// The record: magic, size, the blob (which carries its own CRC-32), and a CRC-32 of the
// record, so that RAM holding anything else at power-up reads as "nothing stored" and
// leaves the defaults without a parameter error.
#include <cstddef>
#include <cstdint>

#include "firmware/unit/parameters/crc32.hpp"
#include "firmware/unit/parameters/parameter_store.hpp"

namespace servopneu::target {

template <std::size_t Capacity>
class RamParameterStore final : public fw::unit::ParameterStore {
 public:
  struct Record {
    std::uint32_t magic;
    std::uint32_t size;
    std::uint8_t blob[Capacity];
    std::uint32_t crc;
  };

  explicit RamParameterStore(Record& record) : record_(record) {}

  bool load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) override {
    if (record_.magic != kMagic || record_.size > Capacity || record_.size > capacity) return false;
    if (record_crc() != record_.crc) return false;
    for (std::size_t i = 0; i < record_.size; ++i) buffer[i] = record_.blob[i];
    size = record_.size;
    return true;
  }
  bool save(const std::uint8_t* data, std::size_t size) override {
    if (size > Capacity) return false;
    record_.magic = 0;  // invalid while being written
    record_.size = static_cast<std::uint32_t>(size);
    for (std::size_t i = 0; i < size; ++i) record_.blob[i] = data[i];
    record_.crc = record_crc();
    record_.magic = kMagic;
    return true;
  }

 private:
  static constexpr std::uint32_t kMagic = 0x53505553u;  // "SUPS"
  std::uint32_t record_crc() const {
    return fw::unit::crc32(record_.blob, record_.size) ^ record_.size;
  }

  Record& record_;
};

}  // namespace servopneu::target
