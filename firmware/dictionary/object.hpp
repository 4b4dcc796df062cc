#pragma once
// One object of the unit's object dictionary, in the spirit of CiA 301: everything the unit
// exposes (PLC objects, unit settings, each law's parameters, signals, error codes, and
// later commissioning results, homing and position records) is described by one of these,
// declared beside the struct that owns it. The register map, the parameter blob, the
// scenario keys, the trace and web columns, the page's editor and docs/plc.md walk these
// descriptions; none of them lists an object again.
//
// Addresses are permanent: each block of objects owns a fixed range (address_blocks.hpp)
// and an object's address is its block's base plus an offset written beside it, so adding
// an object at the end of a block never moves another one.
#include <cstdint>

namespace servopneu::fw::dictionary {

enum class RegisterSpace : std::uint8_t { holding, input };

// Register encoding: 16-bit values take one register, 32-bit two (high word first).
enum class ObjectType : std::uint8_t { u16, i16, u32, i32, f32 };

constexpr std::uint16_t register_count(ObjectType type) {
  return type == ObjectType::u16 || type == ObjectType::i16 ? 1 : 2;
}

constexpr const char* type_name(ObjectType type) {
  switch (type) {
    case ObjectType::u16:
      return "u16";
    case ObjectType::i16:
      return "i16";
    case ObjectType::u32:
      return "u32";
    case ObjectType::i32:
      return "i32";
    case ObjectType::f32:
      return "f32";
  }
  return "?";
}

// Who may write an object, and when.
enum class Access : std::uint8_t {
  read_only,           // input registers, and holding objects the unit only reports
  read_write,          // the PLC (and the page) at any time, e.g. the controlword
  write_when_disabled  // only while the drive is not in Operation enabled, never by an RTU
                       // broadcast (a unit setting or a law parameter)
};

constexpr const char* access_name(Access access) {
  switch (access) {
    case Access::read_only:
      return "ro";
    case Access::read_write:
      return "rw";
    case Access::write_when_disabled:
      return "rw, disabled only";
  }
  return "?";
}

// The description every consumer walks. `min`/`max`/`default_value` are in the object's
// register encoding (the unit's integer nm, um/s, ... or the float's SI value).
struct ObjectInfo {
  RegisterSpace space;
  std::uint16_t address;
  const char* name;  // one name everywhere: registers, blob, scenario keys, columns, page
  ObjectType type;
  const char* unit;
  Access access;
  double min;
  double max;
  double default_value;
  const char* doc;  // one line
};

}  // namespace servopneu::fw::dictionary
