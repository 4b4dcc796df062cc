// Scenario keys of the [faults] table: a position-sensor fault or a supply loss the twin
// injects at a set time, to see the unit's fault reaction (docs/plc.md "Faults"), and the
// installation (wiring) faults the commissioning's movement test finds.
#include <limits>

#include "sim/scenario_keys.hpp"

namespace servopneu::sim {

void add_fault_keys(std::vector<KeySpec>& keys) {
  using plant::SensorFaultKind;
  keys.push_back(choice_key<SensorFaultKind>(
      "faults.sensor",
      "position-sensor fault injected from faults.at_s on: stuck_line (cable cut, lines "
      "high), frozen (reading stays), noise_burst (faults.noise_m RMS per period)",
      {{"none", SensorFaultKind::none},
       {"stuck_line", SensorFaultKind::stuck_line},
       {"frozen", SensorFaultKind::frozen},
       {"noise_burst", SensorFaultKind::noise_burst}},
      [](Scenario& s) -> SensorFaultKind& { return s.axis.sensor.fault.kind; }));
  keys.push_back(number_key("faults.at_s", "s", "the sensor fault starts here", 0, 3600,
                            [](Scenario& s) -> double& { return s.axis.sensor.fault.at_s; }));
  KeySpec duration = number_key(
      "faults.duration_s", "s", "how long the sensor fault lasts (default: to the end of the run)",
      0, 3600, [](Scenario& s) -> double& { return s.axis.sensor.fault.duration_s; }, true);
  // Infinity ("to the end") is shown as JSON null, which nlohmann writes for inf anyway.
  duration.read = [](const Scenario& s) -> nlohmann::json {
    const double d = s.axis.sensor.fault.duration_s;
    return d == std::numeric_limits<double>::infinity() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(d);
  };
  keys.push_back(duration);
  keys.push_back(number_key(
      "faults.noise_m", "m", "RMS of the noise burst, one draw per period", 0, 0.1,
      [](Scenario& s) -> double& { return s.axis.sensor.fault.noise_m; }, true));
  KeySpec supply = number_key(
      "faults.supply_loss_at_s", "s",
      "the supply line is cut here: the valve's supply port sees the atmosphere (default: never)",
      0, 3600, [](Scenario& s) -> double& { return s.axis.gas.supply_lost_at_s; });
  supply.read = [](const Scenario& s) -> nlohmann::json {
    const double t = s.axis.gas.supply_lost_at_s;
    return t == std::numeric_limits<double>::infinity() ? nlohmann::json(nullptr)
                                                        : nlohmann::json(t);
  };
  keys.push_back(supply);
  // Installation faults, present from the start: what the commissioning's movement test
  // must find (servopneu identify).
  keys.push_back(bool_key("faults.tubing_swapped",
                          "the tubes on valve ports 2 and 4 are swapped (chambers A and B)",
                          [](Scenario& s) -> bool& { return s.axis.wiring.tubing_swapped; }));
  keys.push_back(
      bool_key("faults.valve_disconnected",
               "the valve's cable is off: no command reaches it, its spool stays centred",
               [](Scenario& s) -> bool& { return s.axis.wiring.valve_disconnected; }));
  keys.push_back(bool_key("faults.sensor_reversed",
                          "the position sensor counts the wrong way (A/B lines swapped)",
                          [](Scenario& s) -> bool& { return s.axis.wiring.sensor_reversed; }));
  only_with(keys, "faults.sensor", {"stuck_line", "frozen", "noise_burst"},
            {"faults.at_s", "faults.duration_s"});
  only_with(keys, "faults.sensor", {"noise_burst"}, {"faults.noise_m"});
}

}  // namespace servopneu::sim
