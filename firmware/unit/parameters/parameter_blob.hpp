#pragma once
// The persisted form of UnitParameters, layout 3: "SPU1" magic, layout version, record
// count, then one record per parameter object (its holding address, then its value as its
// two registers, the same encoding as the Modbus map), then the CRC-32 of all the bytes
// before it. Big-endian throughout, so a blob is portable between host and board.
//
// Records are keyed by address, not by position, so a blob saved before an object existed
// still loads: that object takes its default (the migration rule, docs/plc.md). A record
// of an address the unit has no object at, or a value outside its object's range, refuses
// the whole blob. Layout 2 (before the object dictionary: row-ordered values of holding
// 110 + 2k) is refused as bad_version; its addresses mean other objects now.
//
// Objects that moved keep loading from a blob saved before they moved: their old address
// is read as the new one (kMovedObjects). The product law's model rows (holding 2500-2524,
// 2570) became the unit's axis model (holding 3000-3026) this way.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/unit/parameters/crc32.hpp"
#include "firmware/unit/parameters/parameter_registers.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"

namespace servopneu::fw::unit {

inline constexpr std::uint8_t kBlobMagic[4] = {'S', 'P', 'U', '1'};
inline constexpr std::size_t kBlobHeaderSize = 8;  // magic, version, count
inline constexpr std::size_t kBlobRecordSize = 6;  // address, two registers
inline constexpr std::size_t kBlobCrcSize = 4;

constexpr std::size_t parameter_blob_size(std::size_t records) {
  return kBlobHeaderSize + kBlobRecordSize * records + kBlobCrcSize;
}

template <typename Real>
inline constexpr std::size_t kParameterBlobSize = parameter_blob_size(kParameterCount<Real>);

enum class BlobStatus : std::uint8_t {
  ok,
  too_short,  // wrong length for its record count
  bad_magic,
  bad_crc,
  bad_version,     // another layout (blob_layout() says which)
  bad_value,       // a value outside its object's range, or the set fails the cross-rules
  unknown_object,  // a record of an address the unit has no parameter object at
};

// An object that moved: a record of `from` is the object now at `to`.
struct MovedObject {
  std::uint16_t from;
  std::uint16_t to;
};
inline constexpr MovedObject kMovedObjects[] = {
    {2500, 3000}, {2502, 3002}, {2504, 3004}, {2506, 3006}, {2508, 3008},
    {2510, 3010}, {2512, 3012}, {2514, 3014}, {2516, 3016}, {2518, 3018},
    {2520, 3020}, {2522, 3022}, {2524, 3024}, {2570, 3026},
};

constexpr std::uint16_t current_address(std::uint16_t stored) {
  for (const MovedObject& m : kMovedObjects)
    if (m.from == stored) return m.to;
  return stored;
}

// Every move lands on an object, from an address no object holds any more.
constexpr bool moved_objects_valid() {
  for (const MovedObject& m : kMovedObjects)
    if (parameter_at<float>(m.to) == nullptr || parameter_at<float>(m.from) != nullptr)
      return false;
  return true;
}
static_assert(moved_objects_valid(), "kMovedObjects: a move to no object, or from a used address");

namespace detail {
inline void put_be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
inline std::uint16_t get_be16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
}  // namespace detail

// The layout version a blob says it has (0 when it is too short or not a parameter blob),
// for the message that names it.
inline std::uint16_t blob_layout(const std::uint8_t* data, std::size_t size) {
  if (size < kBlobHeaderSize) return 0;
  for (std::size_t i = 0; i < 4; ++i) {
    if (data[i] != kBlobMagic[i]) return 0;
  }
  return detail::get_be16(data + 4);
}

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
    std::uint8_t* record = out + kBlobHeaderSize + kBlobRecordSize * k;
    encode_parameter(kParameterTable<Real>[k], params, regs);
    detail::put_be16(record, kParameterTable<Real>[k].address);
    detail::put_be16(record + 2, regs[0]);
    detail::put_be16(record + 4, regs[1]);
  }
  const std::uint32_t crc = crc32(out, size - kBlobCrcSize);
  detail::put_be16(out + size - 4, static_cast<std::uint16_t>(crc >> 16));
  detail::put_be16(out + size - 2, static_cast<std::uint16_t>(crc));
  return size;
}

// Reads a blob; `params` changes only when the whole blob is good (status ok). Objects the
// blob has no record of take their defaults.
template <typename Real>
BlobStatus deserialize_parameters(const std::uint8_t* data, std::size_t size,
                                  UnitParameters<Real>& params) {
  if (size < kBlobHeaderSize) return BlobStatus::too_short;
  for (std::size_t i = 0; i < 4; ++i) {
    if (data[i] != kBlobMagic[i]) return BlobStatus::bad_magic;
  }
  if (detail::get_be16(data + 4) != kParameterLayoutVersion) return BlobStatus::bad_version;
  const std::size_t records = detail::get_be16(data + 6);
  if (size != parameter_blob_size(records)) return BlobStatus::too_short;
  const std::uint32_t stored_crc =
      (std::uint32_t{detail::get_be16(data + size - 4)} << 16) | detail::get_be16(data + size - 2);
  if (crc32(data, size - kBlobCrcSize) != stored_crc) return BlobStatus::bad_crc;
  UnitParameters<Real> next{};
  std::array<bool, kParameterCount<Real>> seen{};
  for (std::size_t r = 0; r < records; ++r) {
    const std::uint8_t* record = data + kBlobHeaderSize + kBlobRecordSize * r;
    const std::uint16_t address = current_address(detail::get_be16(record));
    const int k = dictionary::find_by_address(kParameterTable<Real>, address);
    if (k < 0 || kParameterTable<Real>[k].address != address) {
      return BlobStatus::unknown_object;
    }
    if (seen[static_cast<std::size_t>(k)]) return BlobStatus::bad_value;  // one record each
    seen[static_cast<std::size_t>(k)] = true;
    const std::uint16_t regs[2] = {detail::get_be16(record + 2), detail::get_be16(record + 4)};
    if (!decode_parameter(kParameterTable<Real>[k], regs, next)) return BlobStatus::bad_value;
  }
  if (!parameters_valid(next)) return BlobStatus::bad_value;
  params = next;
  return BlobStatus::ok;
}

}  // namespace servopneu::fw::unit
