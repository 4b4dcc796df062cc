// Scenario keys of a run: open-loop input, duration, period, seed.
#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

void add_run_keys(std::vector<KeySpec>& keys) {
  keys.push_back(points_key(
      "input.valve_volts", "V",
      "open-loop valve command, piecewise constant from each t_s on (5 V = closed centre)", 0, 10,
      [](Scenario& s) -> std::vector<std::pair<double, double>>& { return s.input.valve_volts; }));
  KeySpec start =
      number_key("input.start_position_mm", "mm", "piston at rest here at t = 0", 0, 5000, nullptr);
  start.apply = [](Scenario& s, const KeyValue& v) { s.input.start_position_m = v.number * 1e-3; };
  start.read = [](const Scenario& s) -> nlohmann::json { return s.input.start_position_m * 1e3; };
  keys.push_back(start);
  // [input] duration_s is the open-loop spelling of [run] duration_s; both set one value.
  for (const char* path : {"input.duration_s", "run.duration_s"}) {
    keys.push_back(number_key(
        path, "s", "simulated time", 0, 3600,
        [](Scenario& s) -> double& { return s.run.duration_s; }, true));
  }
  keys.push_back(number_key("run.period_s", "s", "control and logging period", 1e-4, 0.1,
                            [](Scenario& s) -> double& { return s.run.period_s; }));
  keys.push_back(integer_key(
      "run.seed", "seed of every noise source (runs are bit-for-bit reproducible)", 0, 4294967295.0,
      [](Scenario& s, long long seed) { s.run.seed = static_cast<unsigned>(seed); },
      [](const Scenario& s) { return static_cast<long long>(s.run.seed); }));
}

}  // namespace servopneu::sim
