#pragma once
// nlohmann::json (summaries, metrics, effective parameters) as Python objects: objects as
// dicts, arrays as lists, numbers as float/int; NaN and infinities stay floats.
#include <pybind11/pybind11.h>
#include <nlohmann/json.hpp>

namespace servopneu::python {

pybind11::object to_python(const nlohmann::json& value);

}  // namespace servopneu::python
