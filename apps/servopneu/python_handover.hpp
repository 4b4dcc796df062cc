#pragma once
// `servopneu sweep --dask` and `servopneu tune --dask` hand over to the Python package
// built beside this binary (python/servopneu, docs/python.md): this process is replaced
// by `PYTHON -m MODULE ARGS...` with the build's python/ folder first on PYTHONPATH
// (PYTHON: the interpreter the module was built for; SERVOPNEU_PYTHON overrides it).
#include <string>
#include <vector>

namespace servopneu::app {

// Returns only when the interpreter cannot start (or the build has no module), after
// saying why on stderr: then the command's exit code, kExitBadInput.
int hand_over_to_python(const std::string& module, const std::vector<std::string>& args);

}  // namespace servopneu::app
