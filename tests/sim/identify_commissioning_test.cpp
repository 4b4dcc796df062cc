// The commissioning routine on the twin (servopneu identify): each installation fault of
// the [faults] table gives its own code with the piston moved less than 2 mm, the presets
// are identified within the tolerances docs/commissioning.md states (the errors measured
// are printed), and the piston never leaves the unit's soft limits.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim/identify_run.hpp"
#include "sim/scenario.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {
namespace {

using fw::commissioning::CommissioningError;
using fw::commissioning::CommissioningStatus;

std::string scenario_path(const std::string& name) {
  return std::string(SERVOPNEU_SOURCE_DIR) + "/scenarios/commissioning/" + name + ".toml";
}

struct Identified {
  IdentifyOutcome out;
  double max_excursion_m = 0;  // of the true piston from its start
  double min_x_m = 0, max_x_m = 0;
  double soft_min_m = 0, soft_max_m = 0;
};

Identified identify(const std::string& name, const std::vector<std::string>& overrides = {},
                    const IdentifyRepeat& repeat = {}) {
  const Scenario scenario = load_scenario(scenario_path(name), overrides);
  Trace trace(identify_columns());
  Identified r;
  r.out = run_identify(scenario, trace, repeat);
  const auto x = trace.column("x_m");
  r.min_x_m = r.max_x_m = x.front();
  for (const double xi : x) {
    r.max_excursion_m = std::fmax(r.max_excursion_m, std::fabs(xi - x.front()));
    r.min_x_m = std::fmin(r.min_x_m, xi);
    r.max_x_m = std::fmax(r.max_x_m, xi);
  }
  const auto cfg = commissioning_config(scenario);
  r.soft_min_m = cfg.soft_min_m;
  r.soft_max_m = cfg.soft_max_m;
  return r;
}

struct FaultCase {
  const char* scenario;
  const char* set;
  CommissioningError expected;
  // The bound is 2 mm. A fault the pressures tell before the seal breaks away
  // moves it 0.01-0.03 mm; one that needs motion to be seen (a reversed sensor, or any
  // direction fault without pressure sensors) stops at the pulsed test's first counts,
  // measured 0.38-0.47 mm here (1.5-7.3 mm with the slow ramp): bounded at 1 mm.
  double max_move_m = 2e-3;
};

TEST(IdentifyOnTwin, EachInstallationFaultHasItsOwnCodeWithin2mm) {
  const FaultCase cases[] = {
      {"dsnu25_pressure", "faults.tubing_swapped=true", CommissioningError::tubing_swapped},
      {"dsnu25_pressure", "faults.sensor_reversed=true", CommissioningError::sensor_reversed, 1e-3},
      {"dsnu25_pressure", "faults.valve_disconnected=true",
       CommissioningError::valve_not_responding},
      {"dsnu25_pressure", "faults.supply_loss_at_s=0", CommissioningError::supply_missing},
      {"dsnu25_no_pressure", "faults.tubing_swapped=true", CommissioningError::direction_reversed,
       1e-3},
      {"dsnu25_no_pressure", "faults.sensor_reversed=true", CommissioningError::direction_reversed,
       1e-3},
      {"dsnu25_no_pressure", "faults.valve_disconnected=true", CommissioningError::no_motion},
      {"dnc32_pressure", "faults.tubing_swapped=true", CommissioningError::tubing_swapped},
      {"dnc32_pressure", "faults.sensor_reversed=true", CommissioningError::sensor_reversed, 1e-3},
      {"dnc32_no_pressure", "faults.valve_disconnected=true", CommissioningError::no_motion},
  };
  for (const FaultCase& c : cases) {
    const Identified r = identify(c.scenario, {c.set});
    const auto& res = r.out.result;
    EXPECT_EQ(res.status, CommissioningStatus::error) << c.scenario << " " << c.set;
    EXPECT_EQ(res.error, c.expected)
        << c.scenario << " " << c.set << ": " << fw::commissioning::error_text(res.error);
    EXPECT_LT(r.max_excursion_m, c.max_move_m) << c.scenario << " " << c.set;
    std::printf("%-18s %-32s -> %2d, moved %.2f mm\n", c.scenario, c.set,
                static_cast<int>(res.error), r.max_excursion_m * 1e3);
  }
}

double error_of(const nlohmann::json& figure) {
  return figure["relative_error"].is_null() ? 1e9
                                            : std::fabs(figure["relative_error"].get<double>());
}

struct Tolerances {
  double overlap = 0.1;
  // Against the twin's steady speed per command at the routine's commands (what K_v is):
  // -1.0 % on dsnu25, +0.7 % on dnc32 (both directions' mean); each direction within 5 %.
  double velocity_gain = 0.05;
  double natural_frequency = 0.1;
  double mass = 0.1;
  double coulomb = 0.1;
  double viscous = 0.1;
  // The static ramp's peak pressure force once the piston has slid beyond the presliding:
  // -1.6 % on dsnu25, -0.2 % on dnc32 (-14.2 and -8.6 % when the ramp stopped at 0.05 mm).
  double breakaway = 0.1;
};

void expect_identified(const std::string& name, const Tolerances& tol) {
  const Identified r = identify(name);
  const auto& res = r.out.result;
  ASSERT_EQ(res.status, CommissioningStatus::done)
      << name << ": " << fw::commissioning::error_text(res.error);
  const nlohmann::json& f = r.out.identified["figures"];
  std::printf(
      "%s: mass %+.1f %%, overlap %+.1f %%, K_v %+.1f %% (twin) %+.1f %% (linearized model)",
      name.c_str(), f["moving_mass_kg"]["relative_error"].get<double>() * 100,
      f["valve_overlap"]["relative_error"].get<double>() * 100,
      f["velocity_gain_m_s"]["relative_error"].get<double>() * 100,
      (f["velocity_gain_m_s"]["identified"].get<double>() /
           f["velocity_gain_m_s"]["linearized_model"].get<double>() -
       1) *
          100);
  for (const auto& p : f["natural_frequency"])
    std::printf(", w_n(%.0f mm) %+.1f %%", p["position_m"].get<double>() * 1e3,
                p["relative_error"].get<double>() * 100);
  if (f["has_pressure_sensors"].get<bool>())
    std::printf(", Coulomb %+.1f %%, viscous %+.1f %%, breakaway %+.1f %%",
                f["coulomb_friction_n"]["relative_error"].get<double>() * 100,
                f["viscous_friction_n_s_per_m"]["relative_error"].get<double>() * 100,
                f["breakaway_friction_n"]["relative_error"].get<double>() * 100);
  std::printf("\n");
  EXPECT_LT(error_of(f["valve_overlap"]), tol.overlap) << name;
  EXPECT_LT(error_of(f["velocity_gain_positive_m_s"]), tol.velocity_gain) << name;
  EXPECT_LT(error_of(f["velocity_gain_negative_m_s"]), tol.velocity_gain) << name;
  for (const auto& p : f["natural_frequency"])
    EXPECT_LT(error_of(p), tol.natural_frequency) << name << " at " << p["position_m"];
  EXPECT_LT(error_of(f["moving_mass_kg"]), tol.mass) << name;
  if (f["has_pressure_sensors"].get<bool>()) {
    EXPECT_LT(error_of(f["coulomb_friction_n"]), tol.coulomb) << name;
    EXPECT_LT(error_of(f["viscous_friction_n_s_per_m"]), tol.viscous) << name;
    EXPECT_LT(error_of(f["breakaway_friction_n"]), tol.breakaway) << name;
  }
  EXPECT_GE(r.min_x_m, r.soft_min_m) << name;
  EXPECT_LE(r.max_x_m, r.soft_max_m) << name;
}

TEST(IdentifyOnTwin, Dsnu25WithPressureSensors) {
  expect_identified("dsnu25_pressure", {});
}
TEST(IdentifyOnTwin, Dnc32WithPressureSensors) {
  expect_identified("dnc32_pressure", {});
}

// Started again from where a finished run stopped (what the operating window does on a
// second start): the second run must pass its movement test and identify the axis again.
// It used to stop with pressure_sensors_swapped on dsnu25 with pressures.
TEST(IdentifyOnTwin, StartedAgainWhereTheLastRunStopped) {
  for (const char* name : {"dsnu25_pressure", "dnc32_pressure", "dsnu25_no_pressure"}) {
    const Identified r = identify(name, {}, IdentifyRepeat{2, 1.0});
    EXPECT_EQ(r.out.result.status, CommissioningStatus::done)
        << name << ": " << fw::commissioning::error_text(r.out.result.error);
  }
  // Aborted (halt) in each phase, then started again where the piston came to rest. Before
  // start() reset the last run's intermediates, the restarts after 9 s and 15 s (velocity
  // runs) failed with identification_failed. The one aborted at 18 s (the burst's end)
  // failed too until December 23: the abort left both chambers near supply and the piston
  // creeping, the second run's breakaway figures came out near zero and its positioning
  // and run commands (-0.012) stayed inside the overlap until the phase timed out; both
  // now raise themselves while the piston does not answer.
  for (const double abort_s : {1.0, 3.0, 6.0, 9.0, 12.0, 15.0, 18.0, 21.0, 24.0}) {
    const Identified r = identify("dsnu25_pressure", {}, IdentifyRepeat{2, 0.5, abort_s});
    EXPECT_EQ(r.out.result.status, CommissioningStatus::done)
        << "aborted at " << abort_s << " s: " << fw::commissioning::error_text(r.out.result.error);
  }
}

}  // namespace
}  // namespace servopneu::sim
