#pragma once
// A scenario: everything one run needs, read from a TOML file with --set overrides.
// The keys, their units and ranges live in one table (sim/scenario_keys.cpp), which also
// prints the reference (`servopneu keys`) and docs/scenarios.md.
#include <string>
#include <utility>
#include <vector>

#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "plant/axis_params.hpp"

namespace servopneu::sim {

// Open-loop drive of the proportional valve: piecewise constant volts from each t_s on.
struct OpenLoopInput {
  std::vector<std::pair<double, double>> valve_volts{{0.0, 5.0}};  // [t_s, volts]
  double start_position_m = 0.1;  // piston at rest here at t = 0 (mid-stroke of dsnu25)
};

struct RunParams {
  double duration_s = 1.0;
  double period_s = 0.002;  // control / logging period (the thesis's 2 ms)
  unsigned seed = 1;
};

// What the virtual PLC asks the unit to do in a closed-loop run.
enum class DemandKind { step, trapezoid, jerk_limited, sine, sequence };

struct DemandSpec {
  DemandKind kind = DemandKind::step;
  double from_m = 0.100;  // the piston starts at rest here, pressures in balance
  double to_m = 0.150;    // the set-point issued at at_s
  double at_s = 0.1;
  double velocity_m_s = 0;       // profile velocity, 0 = the unit's maximum
  double acceleration_m_s2 = 0;  // profile acceleration and deceleration, 0 = maximum
  // sequence: set-points [t_s, position_m] issued in turn ("change set immediately").
  std::vector<std::pair<double, double>> sequence_m;
};

using UnitParameters = fw::unit::UnitParameters<float>;

struct ControllerSpec {
  UnitParameters unit;                   // estimator, demand, limits, monitors
  double computation_delay_s = 0;        // from reading the sensors to the valve command
  double position_window_m = 10e-6;      // target reached tolerance (0x6067)
  double position_window_time_s = 0.01;  // "exact stop" time inside it (0x6068)
  // Following-error supervision (0x6065, 0 = off; 0x6066): the unit's own defaults unless
  // a scenario sets them, so a run supervises the axis as the firmware does out of the box.
  double following_error_window_m = fw::unit::PlcObjects{}.following_error_window_nm * 1e-9;
  double following_error_timeout_s = fw::unit::PlcObjects{}.following_error_timeout_ms * 1e-3;
  // The virtual PLC first commissions the unit (mode -1, docs/commissioning.md), then
  // sends the set-points in Profile Position, their times counted from the routine's end.
  bool commission = false;
};

// integrator.long_steps: the fast mode's long steps (docs/twin.md) on, off, or chosen by the
// kind of run. automatic: on only where no controller closes the loop (an open-loop run's
// valve schedule), where they stay below 1 um of the reference integrator and make a run
// several times faster; off wherever a controller reads the twin (the unit's closed loop,
// identification, the campaign, serve, the Python Twin and Unit), where any change of the
// twin, however small, can flip a recorded outcome (a settled count, a sweep verdict).
enum class LongStepsChoice { automatic, on, off };

struct Scenario {
  std::string source;  // the file it came from, for messages and the summary
  // axis.integrator.long_steps: the value for a run with a controller in the loop
  // (takes_long_steps(*this, true)); run_open_loop asks again.
  plant::AxisParams axis;
  LongStepsChoice long_steps = LongStepsChoice::automatic;
  OpenLoopInput input;
  RunParams run;
  // A closed-loop run has a [controller] or [demand] section.
  bool closed_loop = false;
  ControllerSpec controller;
  DemandSpec demand;
  double settling_band_m = 0;   // 0 = max(0.01 mm, one sensor count)
  double payload_told_kg = -1;  // payload the unit's nominal model is given; < 0: axis.payload_kg
  double spring_told_n_per_m = -1;  // spring rate the unit is told; < 0: axis.spring_n_per_m
};

// Reads `path`, applies the overrides ("section.key=value", TOML value syntax; bare words
// are strings), checks every key, type, range and cross-field rule. Throws ScenarioError.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& overrides = {});

// The built-in closed-loop scenario (the dsnu25 lab axis, the unit's default law), with
// overrides; what `servopneu serve` runs without a scenario file.
Scenario default_closed_loop_scenario(const std::vector<std::string>& overrides = {});

// Whether a run of `scenario` takes the long steps: integrator.long_steps = true or false
// forces it; auto takes them only when no controller is in the loop.
bool takes_long_steps(const Scenario& scenario, bool controller_in_loop);

// Volts commanded at time t (piecewise constant; before the first point: closed centre).
double valve_volts_at(const OpenLoopInput& input, double t_s);

}  // namespace servopneu::sim
