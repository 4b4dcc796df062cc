// libFuzzer target: arbitrary bytes as a scenario file, through the one TOML reader, the
// scenario loader and the unit's parameter checks, as `servopneu run` takes them in.
// Oracles, each a crash when violated:
//   - bad input is a ScenarioError (the message `run` prints, exit 2), never another
//     exception, a crash, a hang or a sanitizer report (stack overflow, huge allocation);
//   - a message names the file it is about.
//   - a scenario that loads is one the unit takes or refuses with a ScenarioError.
#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"
#include "sim/unit_setup.hpp"

namespace {

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// The input as a file without touching the disk: a memfd, reached by its /proc path.
const std::string& input_path() {
  static const std::string path = [] {
    const int fd = ::memfd_create("scenario.toml", MFD_CLOEXEC);
    check(fd >= 0);
    return "/proc/self/fd/" + std::to_string(fd);
  }();
  return path;
}

void write_input(const std::uint8_t* data, std::size_t size) {
  const int fd = std::stoi(input_path().substr(14));
  check(::ftruncate(fd, 0) == 0);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pwrite(fd, data + done, size - done, static_cast<off_t>(done));
    check(n > 0);
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  write_input(data, size);
  using namespace servopneu::sim;
  Scenario scenario;
  try {
    scenario = load_scenario(input_path());
  } catch (const ScenarioError& e) {
    check(std::string(e.what()).find(input_path()) != std::string::npos);
    return 0;
  }
  if (scenario.closed_loop) {
    try {
      auto unit = std::make_unique<SimUnit>();
      configure_unit(scenario, *unit);
    } catch (const ScenarioError&) {
    }
  }
  return 0;
}
