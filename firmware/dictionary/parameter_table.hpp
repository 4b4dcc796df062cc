#pragma once
// Machinery for parameter objects (firmware/dictionary/object.hpp) that are fields of a
// struct: a Row names one field of the struct that owns it, with its offset in its block,
// register type, unit, range and doc. Rows are declared beside their struct (e.g.
// firmware/estimation/estimator_objects.hpp); a composite (the unit's UnitParameters)
// lifts each struct's rows into one address-sorted table of ParamDescriptors at its
// block's base. The register map, the persistence blob, the scenario keys, the page and
// docs/plc.md all walk that table. Values pass as double: exact for every int32 and
// float32, and never in the 2 ms path. No heap; everything is built at compile time.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>
#include <utility>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"

namespace servopneu::fw::dictionary {

// A parameter object takes two registers: i32 (two's complement) or f32, high word first.
using ParamType = ObjectType;
inline constexpr std::uint16_t kParamRegisters = 2;

// Wide bound of a real-valued gain or threshold: a type bound only; the owner's valid()
// decides (e.g. pid.u_min < pid.u_max).
inline constexpr double kWide = 1e9;

// One field of the struct S.
template <typename S>
struct Row {
  std::uint16_t offset;  // from its block's base: permanent, even, never reused
  const char* name;
  const char* unit;
  ParamType type;
  double min;
  double max;
  const char* doc;
  double (*get)(const S&);
  void (*set)(S&, double);
  // A selector whose write first writes its preset into other fields (the sliding mode
  // configuration): the other values of the same write then override the preset.
  void (*apply_preset)(S&, double) = nullptr;
};

// One parameter object of the composite P, at its permanent address.
template <typename P>
struct ParamDescriptor {
  std::uint16_t address;
  const char* name;
  const char* unit;
  ParamType type;
  double min;
  double max;
  const char* doc;
  double (*get)(const P&);
  void (*set)(P&, double);
  void (*apply_preset)(P&, double);
};

namespace detail {
template <typename T>
constexpr double to_double(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::underlying_type_t<T>>(value));
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? 1.0 : 0.0;
  } else {
    return static_cast<double>(value);
  }
}
template <typename T>
constexpr void from_double(T& field, double value) {
  if constexpr (std::is_enum_v<T>) {
    field = static_cast<T>(static_cast<std::underlying_type_t<T>>(value));
  } else if constexpr (std::is_same_v<T, bool>) {
    field = value != 0.0;
  } else {
    field = static_cast<T>(value);
  }
}
}  // namespace detail

// A Row of `S` for `s.FIELD` (FIELD may be a nested member path or an array element).
#define SERVOPNEU_ROW(S, OFFSET, NAME, UNIT_TEXT, TYPE, LO, HI, FIELD, DOC)                  \
  ::servopneu::fw::dictionary::Row<S> {                                                      \
    OFFSET, NAME, UNIT_TEXT, ::servopneu::fw::dictionary::ParamType::TYPE, LO, HI, DOC,      \
        [](const S& s) -> double {                                                           \
          return ::servopneu::fw::dictionary::detail::to_double(s.FIELD);                    \
        },                                                                                   \
        [](S& s, double v) { ::servopneu::fw::dictionary::detail::from_double(s.FIELD, v); } \
  }

// Whether `value` is acceptable for the entry: finite, in range, integral for i32.
template <typename Entry>
constexpr bool value_in_range(const Entry& d, double value) {
  if (!std::isfinite(value) || value < d.min || value > d.max) return false;
  return d.type != ParamType::i32 || std::trunc(value) == value;
}

// Every entry of `table` in range in `params`.
template <typename Table, typename Params>
bool all_in_range(const Table& table, const Params& params) {
  for (const auto& d : table) {
    if (!value_in_range(d, d.get(params))) return false;
  }
  return true;
}

// Lifting a struct's rows into the composite P: Part::of(p) is the struct inside p.
namespace detail {
template <typename P, typename Part, const auto& Rows, std::size_t I>
double lifted_get(const P& p) {
  return Rows[I].get(Part::of(p));
}
template <typename P, typename Part, const auto& Rows, std::size_t I>
void lifted_set(P& p, double v) {
  Rows[I].set(Part::of(p), v);
}
template <typename P, typename Part, const auto& Rows, std::size_t I>
void lifted_preset(P& p, double v) {
  Rows[I].apply_preset(Part::of(p), v);
}
template <typename P, typename Part, const auto& Rows, std::size_t... I>
constexpr std::array<ParamDescriptor<P>, sizeof...(I)> lift(const AddressBlock& block,
                                                            std::index_sequence<I...>) {
  return {{ParamDescriptor<P>{
      static_cast<std::uint16_t>(block.first + Rows[I].offset), Rows[I].name, Rows[I].unit,
      Rows[I].type, Rows[I].min, Rows[I].max, Rows[I].doc, &lifted_get<P, Part, Rows, I>,
      &lifted_set<P, Part, Rows, I>,
      Rows[I].apply_preset != nullptr ? &lifted_preset<P, Part, Rows, I> : nullptr}...}};
}
}  // namespace detail

// The rows `Rows` (an array of Row of the struct Part::of(P&) returns) in `block`.
template <typename P, typename Part, const auto& Rows>
constexpr auto block_rows(const AddressBlock& block) {
  return detail::lift<P, Part, Rows>(block, std::make_index_sequence<std::size(Rows)>{});
}

template <typename T, std::size_t... N>
constexpr std::array<T, (N + ...)> concat(const std::array<T, N>&... parts) {
  std::array<T, (N + ...)> out{};
  std::size_t k = 0;
  ((([&] {
     for (const auto& x : parts) out[k++] = x;
   })()),
   ...);
  return out;
}

// Addresses strictly increasing, two registers apart at least, each object inside one of
// `blocks`: the register map's lookup relies on it, and a moved object fails to compile.
template <typename Table, std::size_t N>
constexpr bool addresses_valid(const Table& table, const AddressBlock* const (&blocks)[N]) {
  for (std::size_t k = 0; k < table.size(); ++k) {
    const AddressBlock* block = block_of(blocks, table[k].address);
    if (block == nullptr || table[k].address + kParamRegisters - 1 > block->last) return false;
    if (k > 0 && table[k - 1].address + kParamRegisters > table[k].address) return false;
  }
  return true;
}

// Index of the object whose registers include `address`, or -1 (an address in a gap).
template <typename Table>
constexpr int find_by_address(const Table& table, std::uint32_t address) {
  std::size_t lo = 0;
  std::size_t hi = table.size();
  while (lo < hi) {  // first entry with address > `address`
    const std::size_t mid = (lo + hi) / 2;
    if (table[mid].address <= address) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  if (lo == 0) return -1;
  const auto& d = table[lo - 1];
  return address < std::uint32_t{d.address} + kParamRegisters ? static_cast<int>(lo - 1) : -1;
}

}  // namespace servopneu::fw::dictionary
