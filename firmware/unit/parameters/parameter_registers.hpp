#pragma once
// One parameter row <-> its two registers (i32 two's complement or IEEE float32, high
// word first). Shared by the Modbus map and the persistence blob.
#include <cmath>
#include <cstdint>

#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/register_codec.hpp"

namespace servopneu::fw::unit {

template <typename Params>
void encode_parameter(const ParamDescriptor<Params>& d, const Params& params, std::uint16_t* regs) {
  const double value = d.get(params);
  if (d.type == ParamType::f32) {
    put_f32(regs, static_cast<float>(value));
  } else {
    put_i32(regs, static_cast<std::int32_t>(value));
  }
}

// Decodes and range-checks; `params` is written only when the value is acceptable.
template <typename Params>
bool decode_parameter(const ParamDescriptor<Params>& d, const std::uint16_t* regs, Params& params) {
  const double value = d.type == ParamType::f32 ? static_cast<double>(get_f32(regs))
                                                : static_cast<double>(get_i32(regs));
  if (!value_in_range(d, value)) return false;
  d.set(params, value);
  return true;
}

}  // namespace servopneu::fw::unit
