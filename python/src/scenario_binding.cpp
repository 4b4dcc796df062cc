// Scenario, load_scenario, keys and ScenarioError: the loader of sim/scenario.cpp on files,
// dicts and overrides, with its messages; a ScenarioError carries file, line and key.
#include <regex>
#include <sstream>

#include <pybind11/stl.h>

#include "python/src/bindings.hpp"
#include "python/src/json_convert.hpp"
#include "python/src/py_scenario.hpp"
#include "sim/closed_loop.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/toml_file.hpp"

namespace py = pybind11;

namespace servopneu::python {

namespace {

toml::array to_toml_array(const py::handle& list);

// One Python value as TOML: bool, int (numpy's too), float, str, list/tuple, dict.
void put_value(toml::table& table, const std::string& key, const py::handle& value) {
  const auto object = py::reinterpret_borrow<py::object>(value);
  if (py::isinstance<py::bool_>(value)) {
    table.insert_or_assign(key, value.cast<bool>());
  } else if (py::isinstance<py::dict>(value)) {
    toml::table sub;
    for (const auto& [k, v] : value.cast<py::dict>()) put_value(sub, py::str(k), v);
    table.insert_or_assign(key, std::move(sub));
  } else if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    table.insert_or_assign(key, to_toml_array(value));
  } else if (py::isinstance<py::str>(value)) {
    table.insert_or_assign(key, value.cast<std::string>());
  } else if (py::hasattr(value, "__index__") && !py::isinstance<py::float_>(value)) {
    table.insert_or_assign(key, object.attr("__index__")().cast<std::int64_t>());
  } else if (py::hasattr(value, "__float__")) {
    table.insert_or_assign(key, object.attr("__float__")().cast<double>());
  } else {
    throw sim::ScenarioError("<dict>: " + key + " = " + std::string(py::repr(value)) +
                             ": not a TOML value (bool, int, float, str, list or dict)");
  }
}

toml::array to_toml_array(const py::handle& list) {
  toml::array out;
  toml::table holder;  // put_value's conversions, one element at a time
  for (const auto& element : list) {
    put_value(holder, "v", element);
    holder.get("v")->visit([&out](const auto& concrete) { out.push_back(concrete); });
  }
  return out;
}

// {"axis": {"preset": "dnc32"}} and {"axis.preset": "dnc32"} alike.
toml::table dict_to_table(const py::dict& dict) {
  toml::table root;
  for (const auto& [k, v] : dict) {
    const std::string key = py::str(k);
    const auto dot = key.find('.');
    if (!py::isinstance<py::dict>(v) && dot != std::string::npos) {
      const std::string section = key.substr(0, dot);
      if (!root.contains(section)) root.insert(section, toml::table{});
      auto* table = root.get_as<toml::table>(section);
      if (!table)
        throw sim::ScenarioError("<dict>: '" + section + "' must be a section such as [axis]");
      put_value(*table, key.substr(dot + 1), v);
    } else {
      put_value(root, key, v);
    }
  }
  return root;
}

py::object toml_to_python(const toml::node& node) {
  if (const auto* t = node.as_table()) {
    py::dict d;
    for (const auto& [k, v] : *t) d[py::str(std::string(k.str()))] = toml_to_python(v);
    return d;
  }
  if (const auto* a = node.as_array()) {
    py::list l;
    for (const auto& v : *a) l.append(toml_to_python(v));
    return l;
  }
  if (const auto* b = node.as_boolean()) return py::bool_(b->get());
  if (const auto* i = node.as_integer()) return py::int_(i->get());
  if (const auto* f = node.as_floating_point()) return py::float_(f->get());
  if (const auto* s = node.as_string()) return py::str(s->get());
  return py::none();
}

// Overrides as --set takes them: a list of "section.key=value" or a dict {key: value}.
std::vector<std::string> override_texts(const py::object& overrides) {
  std::vector<std::string> out;
  if (overrides.is_none()) return out;
  if (py::isinstance<py::dict>(overrides)) {
    for (const auto& [k, v] : overrides.cast<py::dict>()) {
      if (py::isinstance<py::str>(v)) {
        out.push_back(std::string(py::str(k)) + "=" + v.cast<std::string>());
        continue;
      }
      toml::table holder;
      put_value(holder, "v", v);
      std::ostringstream text;
      holder.get("v")->visit([&text](const auto& concrete) { text << concrete; });
      out.push_back(std::string(py::str(k)) + "=" + text.str());
    }
    return out;
  }
  for (const auto& item : overrides) out.push_back(py::str(item));
  return out;
}

// file, line and key out of the loader's message forms: "path:line: key = value: ...",
// "path:line: unknown key 'key'", "--set key=value: ...", "<dict>: key ...".
void describe_error(const std::string& message, py::object& error) {
  static const std::regex located(R"(^(.+?):(\d+)(?::\d+)?: ([\s\S]*)$)");
  static const std::regex set_arg(R"(^--set ([^=:]+)=)");
  static const std::regex unknown(R"(unknown key '([^']+)')");
  static const std::regex leading_key(R"(^([A-Za-z_][A-Za-z0-9_]*(?:\.[A-Za-z0-9_]+)+)\b)");
  py::object file = py::none(), line = py::none(), key = py::none();
  std::smatch m;
  std::string rest = message;
  if (std::regex_search(message, m, set_arg)) {
    file = py::str("--set");
    key = py::str(m[1].str());
  } else if (std::regex_match(message, m, located)) {
    file = py::str(m[1].str());
    line = py::int_(std::stoi(m[2].str()));
    rest = m[3].str();
  } else if (const auto colon = message.find(": "); colon != std::string::npos) {
    file = py::str(message.substr(0, colon));
    rest = message.substr(colon + 2);
  }
  if (key.is_none()) {
    if (std::regex_search(rest, m, unknown) || std::regex_search(rest, m, leading_key))
      key = py::str(m[1].str());
  }
  error.attr("file") = file;
  error.attr("line") = line;
  error.attr("key") = key;
}

PyScenario from_dict(const py::dict& dict, const py::object& overrides, const std::string& source) {
  return PyScenario::load(source, dict_to_table(dict), override_texts(overrides));
}

PyScenario from_text(const std::string& text, const std::string& source) {
  return PyScenario::load(source, sim::parse_toml_text(text, source, "scenario"), {});
}

}  // namespace

void bind_scenario(py::module_& m) {
  static py::exception<sim::ScenarioError> error_type(m, "ScenarioError", PyExc_ValueError);
  error_type.doc() =
      "A scenario the loader refuses; the message names file, line, key and what is allowed "
      "(the CLI's message). Attributes: file, line (None for a dict), key (None if none).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sim::ScenarioError& e) {
      py::object error = py::reinterpret_borrow<py::object>(error_type)(py::str(e.what()));
      describe_error(e.what(), error);
      PyErr_SetObject(error_type.ptr(), error.ptr());
    }
  });

  py::class_<PyScenario>(m, "Scenario", "A checked scenario (docs/scenarios.md), picklable.")
      .def_static("from_dict", &from_dict, py::arg("keys"), py::arg("overrides") = py::none(),
                  py::arg("source") = "<dict>",
                  "A scenario from {section: {key: value}} or {\"section.key\": value}, with "
                  "the checks and messages of a scenario file.")
      .def_static("from_toml", &from_text, py::arg("text"), py::arg("source") = "<toml>")
      .def(
          "with_overrides",
          [](const PyScenario& s, const py::object& overrides) {
            return PyScenario::load(s.source, s.keys, override_texts(overrides));
          },
          py::arg("overrides"), "A copy with --set style overrides (list or dict) applied.")
      .def("to_dict", [](const PyScenario& s) { return toml_to_python(s.keys); })
      .def("to_toml", &PyScenario::to_toml)
      .def_readonly("source", &PyScenario::source)
      .def_property_readonly("closed_loop",
                             [](const PyScenario& s) { return s.scenario.closed_loop; })
      .def_property_readonly("duration_s",
                             [](const PyScenario& s) { return s.scenario.run.duration_s; })
      .def_property_readonly("period_s",
                             [](const PyScenario& s) { return s.scenario.run.period_s; })
      .def_property_readonly("columns",
                             [](const PyScenario& s) { return sim::trace_columns(s.scenario); })
      .def_property_readonly(
          "parameters",
          [](const PyScenario& s) { return to_python(sim::scenario_to_json(s.scenario)); },
          "Every key's effective value, by section (summary.json's parameters).")
      .def("__repr__",
           [](const PyScenario& s) {
             return "<servopneu.Scenario " + s.source +
                    (s.scenario.closed_loop ? " closed loop, " : " open loop, ") +
                    std::to_string(s.scenario.run.duration_s) + " s>";
           })
      .def(py::pickle([](const PyScenario& s) { return py::make_tuple(s.source, s.to_toml()); },
                      [](const py::tuple& state) {
                        return from_text(state[1].cast<std::string>(),
                                         state[0].cast<std::string>());
                      }));

  m.def(
      "load_scenario",
      [](const std::string& path, const py::object& overrides) {
        return PyScenario::load(path, sim::parse_toml_file(path, "scenario"),
                                override_texts(overrides));
      },
      py::arg("path"), py::arg("overrides") = py::none(),
      "Reads a scenario file with overrides (a list of \"section.key=value\" or a dict), as "
      "`servopneu run --set` does. Raises ScenarioError.");

  m.def(
      "keys",
      [] {
        py::list out;
        for (const auto& key : sim::scenario_keys()) {
          py::dict d;
          d["key"] = key.path;
          d["unit"] = key.unit;
          d["allowed"] = key.allowed();
          d["help"] = key.help;
          d["acts_when"] = key.acts_when();
          out.append(d);
        }
        return out;
      },
      "Every scenario key (servopneu keys): key, unit, allowed, help, acts_when.");
}

}  // namespace servopneu::python
