#pragma once
// The PLC objects of holding registers 0-17 (docs/plc.md) <-> their register image, walked
// from kPlcObjects: each row's address, type and range, nothing by hand.
#include <cstdint>

#include "firmware/dictionary/object.hpp"
#include "firmware/unit/plc/object_codec.hpp"
#include "firmware/unit/plc/plc_objects.hpp"

namespace servopneu::fw::unit::detail {

// `r` is the image of holding 0.. (index = address).
inline void encode_plc(const PlcObjects& p, std::uint16_t* r) {
  for (const PlcObjectRow& row : kPlcObjects) {
    put_object(row.object.type, row.get(p), r + row.object.address);
  }
}

// False when a value is outside its object's range (the write is then refused with 03).
inline bool decode_plc(const std::uint16_t* r, PlcObjects& p) {
  for (const PlcObjectRow& row : kPlcObjects) {
    const double v = get_object(row.object.type, r + row.object.address);
    if (!(v >= row.object.min && v <= row.object.max)) return false;
    if (row.allowed != nullptr && !row.allowed(v)) return false;
    row.set(p, v);
  }
  return true;
}

}  // namespace servopneu::fw::unit::detail
