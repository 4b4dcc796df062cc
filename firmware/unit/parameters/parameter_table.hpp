#pragma once
// Machinery for a flat parameter table: each entry names a field of a parameter struct,
// its register type, unit and range. The register map (holding 110 + 2k), the persistence
// blob and docs/plc.md all walk the same table, so a parameter exists in one place.
// Values pass as double: exact for every int32 and float32, and never in the 2 ms path.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace servopneu::fw::unit {

enum class ParamType : std::uint8_t { i32, f32 };

template <typename Params>
struct ParamDescriptor {
  const char* name;
  const char* unit;
  ParamType type;
  double min;
  double max;
  double (*get)(const Params&);
  void (*set)(Params&, double);
};

namespace detail {
template <typename T>
double to_double(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::underlying_type_t<T>>(value));
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? 1.0 : 0.0;
  } else {
    return static_cast<double>(value);
  }
}
template <typename T>
void from_double(T& field, double value) {
  if constexpr (std::is_enum_v<T>) {
    field = static_cast<T>(static_cast<std::underlying_type_t<T>>(value));
  } else if constexpr (std::is_same_v<T, bool>) {
    field = value != 0.0;
  } else {
    field = static_cast<T>(value);
  }
}
}  // namespace detail

// One table row for `params.FIELD` (FIELD may be a nested member path).
#define SERVOPNEU_PARAM(PARAMS, NAME, UNIT_TEXT, TYPE, LO, HI, FIELD)                       \
  ::servopneu::fw::unit::ParamDescriptor<PARAMS> {                                          \
    NAME, UNIT_TEXT, ::servopneu::fw::unit::ParamType::TYPE, LO, HI,                        \
        [](const PARAMS& p) -> double {                                                     \
          return ::servopneu::fw::unit::detail::to_double(p.FIELD);                         \
        },                                                                                  \
        [](PARAMS& p, double v) { ::servopneu::fw::unit::detail::from_double(p.FIELD, v); } \
  }

// Whether `value` is acceptable for the entry: finite, in range, integral for i32.
template <typename Params>
bool value_in_range(const ParamDescriptor<Params>& d, double value) {
  if (!std::isfinite(value) || value < d.min || value > d.max) return false;
  return d.type != ParamType::i32 || std::trunc(value) == value;
}

// Every entry of `table` in range in `params`.
template <typename Params, std::size_t N>
bool all_in_range(const ParamDescriptor<Params> (&table)[N], const Params& params) {
  for (const auto& d : table) {
    if (!value_in_range(d, d.get(params))) return false;
  }
  return true;
}

}  // namespace servopneu::fw::unit
