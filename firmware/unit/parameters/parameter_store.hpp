#pragma once
// Where the parameter blob lives between power cycles: flash on a board, a file on the
// host (io/modbus/file_parameter_store.hpp). The store moves bytes; the blob format
// (parameter_blob.hpp) checks version and CRC.
#include <cstddef>
#include <cstdint>

namespace servopneu::fw::unit {

class ParameterStore {
 public:
  // Copies the stored blob into `buffer`; false when nothing is stored or it cannot be read.
  virtual bool load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) = 0;
  // Replaces the stored blob as one step: after a crash either the old or the new is there.
  virtual bool save(const std::uint8_t* data, std::size_t size) = 0;

 protected:
  ~ParameterStore() = default;
};

}  // namespace servopneu::fw::unit
