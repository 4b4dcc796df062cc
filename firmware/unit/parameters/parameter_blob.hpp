#pragma once
// The persisted form of UnitParameters: "SPU1" magic, layout version, row count, each row
// as its two registers (the same encoding as the Modbus map), then the CRC-32 of all the
// bytes before it. Big-endian throughout, so a blob is portable between host and board.
#include <cstddef>
#include <cstdint>

#include "firmware/unit/parameters/crc32.hpp"
#include "firmware/unit/parameters/parameter_registers.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"

namespace servopneu::fw::unit {

inline constexpr std::uint8_t kBlobMagic[4] = {'S', 'P', 'U', '1'};

template <typename Real>
inline constexpr std::size_t kParameterBlobSize = 4 + 2 + 2 + 4 * kParameterCount<Real> + 4;

enum class BlobStatus : std::uint8_t { ok, too_short, bad_magic, bad_crc, bad_version, bad_value };

namespace detail {
inline void put_be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
inline std::uint16_t get_be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
}  // namespace detail

// Writes the blob into `out` (capacity at least kParameterBlobSize); returns its size.
template <typename Real>
std::size_t serialize_parameters(const UnitParameters<Real>& params, std::uint8_t* out,
                                 std::size_t capacity) {
  constexpr std::size_t size = kParameterBlobSize<Real>;
  if (capacity < size) return 0;
  for (std::size_t i = 0; i < 4; ++i) out[i] = kBlobMagic[i];
  detail::put_be16(out + 4, kParameterLayoutVersion);
  detail::put_be16(out + 6, static_cast<std::uint16_t>(kParameterCount<Real>));
  std::uint16_t regs[2];
  for (std::size_t k = 0; k < kParameterCount<Real>; ++k) {
    encode_parameter(kParameterTable<Real>[k], params, regs);
    detail::put_be16(out + 8 + 4 * k, regs[0]);
    detail::put_be16(out + 10 + 4 * k, regs[1]);
  }
  const std::uint32_t crc = crc32(out, size - 4);
  detail::put_be16(out + size - 4, static_cast<std::uint16_t>(crc >> 16));
  detail::put_be16(out + size - 2, static_cast<std::uint16_t>(crc));
  return size;
}

// Reads a blob; `params` changes only when the whole blob is good (status ok).
template <typename Real>
BlobStatus deserialize_parameters(const std::uint8_t* data, std::size_t size,
                                  UnitParameters<Real>& params) {
  if (size < 8) return BlobStatus::too_short;
  for (std::size_t i = 0; i < 4; ++i) {
    if (data[i] != kBlobMagic[i]) return BlobStatus::bad_magic;
  }
  // A blob of another layout (an older firmware's, with fewer rows) has another size: it is
  // named as such, not as a truncated file.
  if (detail::get_be16(data + 4) != kParameterLayoutVersion ||
      detail::get_be16(data + 6) != kParameterCount<Real>) {
    return BlobStatus::bad_version;
  }
  if (size != kParameterBlobSize<Real>) return BlobStatus::too_short;
  const std::uint32_t stored_crc =
      (std::uint32_t{detail::get_be16(data + size - 4)} << 16) | detail::get_be16(data + size - 2);
  if (crc32(data, size - 4) != stored_crc) return BlobStatus::bad_crc;
  UnitParameters<Real> next = params;
  for (std::size_t k = 0; k < kParameterCount<Real>; ++k) {
    const std::uint16_t regs[2] = {detail::get_be16(data + 8 + 4 * k),
                                   detail::get_be16(data + 10 + 4 * k)};
    if (!decode_parameter(kParameterTable<Real>[k], regs, next)) return BlobStatus::bad_value;
  }
  if (!parameters_valid(next)) return BlobStatus::bad_value;
  params = next;
  return BlobStatus::ok;
}

}  // namespace servopneu::fw::unit
