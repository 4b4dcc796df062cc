// servopneu._servopneu: the C++ simulation (sim/) for Python; the package servopneu
// (python/servopneu/__init__.py) wraps its results in numpy-friendly classes.
#include "python/src/bindings.hpp"

PYBIND11_MODULE(_servopneu, m) {
  m.doc() = "servopneu: the servopneumatic twin and positioning unit (C++, pybind11)";
  servopneu::python::bind_scenario(m);
  servopneu::python::bind_run(m);
  servopneu::python::bind_twin(m);
  servopneu::python::bind_unit(m);
  servopneu::python::bind_sweep(m);
  servopneu::python::bind_tune(m);
}
