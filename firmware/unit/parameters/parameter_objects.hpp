#pragma once
// The parameter rows as objects of the dictionary (firmware/dictionary/object.hpp): what
// `servopneu objects`, docs/plc.md and the page's editor list.
#include <cstddef>

#include "firmware/dictionary/object.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"

namespace servopneu::fw::unit {

template <typename Real = float>
dictionary::ObjectInfo parameter_object(std::size_t k) {
  static const UnitParameters<Real> defaults{};
  const auto& row = kParameterTable<Real>[k];
  return dictionary::ObjectInfo{
      dictionary::RegisterSpace::holding,
      row.address,
      row.name,
      row.type == ParamType::f32 ? dictionary::ObjectType::f32 : dictionary::ObjectType::i32,
      row.unit,
      dictionary::Access::write_when_disabled,
      row.min,
      row.max,
      row.get(defaults),
      row.doc};
}

}  // namespace servopneu::fw::unit
