#pragma once
// Any dictionary object <-> its registers, by its ObjectType (firmware/dictionary/object.hpp).
#include <cstdint>

#include "firmware/dictionary/object.hpp"
#include "firmware/unit/plc/register_codec.hpp"

namespace servopneu::fw::unit::detail {

// An object's value in its register encoding (16 bits: one register; 32 bits: two, high
// word first; f32 as IEEE single), and back. The value is a double, which holds every
// 16- and 32-bit integer exactly; it must already be in the type's range.
inline void put_object(dictionary::ObjectType type, double value, std::uint16_t* r) {
  using dictionary::ObjectType;
  switch (type) {
    case ObjectType::u16:
      r[0] = static_cast<std::uint16_t>(value);
      return;
    case ObjectType::i16:
      r[0] = static_cast<std::uint16_t>(static_cast<std::int16_t>(value));
      return;
    case ObjectType::u32:
      put_u32(r, static_cast<std::uint32_t>(value));
      return;
    case ObjectType::i32:
      put_i32(r, static_cast<std::int32_t>(value));
      return;
    case ObjectType::f32:
      put_f32(r, static_cast<float>(value));
      return;
  }
}

inline double get_object(dictionary::ObjectType type, const std::uint16_t* r) {
  using dictionary::ObjectType;
  switch (type) {
    case ObjectType::u16:
      return r[0];
    case ObjectType::i16:
      return static_cast<std::int16_t>(r[0]);
    case ObjectType::u32:
      return get_u32(r);
    case ObjectType::i32:
      return get_i32(r);
    case ObjectType::f32:
      return static_cast<double>(get_f32(r));
  }
  return 0;
}

}  // namespace servopneu::fw::unit::detail
