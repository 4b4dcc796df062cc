#include "apps/servopneu/python_handover.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "apps/servopneu/commands.hpp"

namespace servopneu::app {

int hand_over_to_python(const std::string& module, const std::vector<std::string>& args) {
#ifdef SERVOPNEU_PYTHON_DIR
  const char* python =
      std::getenv("SERVOPNEU_PYTHON") ? std::getenv("SERVOPNEU_PYTHON") : SERVOPNEU_PYTHON;
  const char* previous = std::getenv("PYTHONPATH");
  const std::string path = std::string(SERVOPNEU_PYTHON_DIR) +
                           (previous && *previous ? std::string(":") + previous : std::string());
  ::setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> all{python, "-m", module};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& arg : all) argv.push_back(arg.data());
  argv.push_back(nullptr);
  ::execv(python, argv.data());
  std::cerr << "servopneu: error: --dask: cannot start " << python << ": " << std::strerror(errno)
            << "\n";
#else
  (void)module;
  (void)args;
  std::cerr << "servopneu: error: --dask needs the Python module, and this build has none "
               "(install pybind11-dev and python3-distributed, then rebuild; docs/python.md)\n";
#endif
  return kExitBadInput;
}

}  // namespace servopneu::app
