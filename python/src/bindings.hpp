#pragma once
// The parts of the module servopneu._servopneu, each registered by its own file.
#include <pybind11/pybind11.h>

namespace servopneu::python {

void bind_scenario(pybind11::module_& m);  // Scenario, load_scenario, keys, ScenarioError
void bind_run(pybind11::module_& m);       // run, run_batch
void bind_twin(pybind11::module_& m);      // Twin: the physics stepped from Python
void bind_unit(pybind11::module_& m);      // Unit: the firmware unit and the twin
void bind_sweep(pybind11::module_& m);     // SweepPlan and the chunk runner of servopneu.dask
void bind_tune(pybind11::module_& m);      // TunePlan and the candidate cost of servopneu.tune

}  // namespace servopneu::python
