#pragma once
// The host's ParameterStore: one file, replaced atomically (write a temporary file in the
// same directory, fsync it, rename it over the old one, fsync the directory), so that a
// crash at any point leaves either the complete old set or the complete new one. A torn
// or damaged file is caught by the blob's CRC when loaded.
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>

#include "firmware/unit/parameter_store.hpp"

namespace servopneu::io::modbus {

class FileParameterStore final : public fw::unit::ParameterStore {
 public:
  explicit FileParameterStore(std::string path) : path_(std::move(path)) {}

  bool load(std::uint8_t* buffer, std::size_t capacity, std::size_t& size) override;
  bool save(const std::uint8_t* data, std::size_t size) override;

  const std::string& path() const { return path_; }
  std::string temporary_path() const { return path_ + ".tmp"; }

 private:
  std::string path_;
};

}  // namespace servopneu::io::modbus
