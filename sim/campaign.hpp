#pragma once
// `servopneu campaign`: the commissioning routine on many twins with seeded random
// parameters (docs/commissioning.md, "Campaign"). Each twin is commissioned exactly as
// `servopneu identify` does it (the routine sees only the HAL), once as assembled and once
// with each installation fault; then the unit's default law runs a set of moves on it,
// once with the identified axis model and once with the nominal (uncommissioned) one.
// Deterministic per seed: a twin's parameters depend only on the seed and its index, and
// every run writes its own slot whatever the thread order.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/identify_run.hpp"
#include "sim/scenario.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim {

// One twin's random parameters, each as the scenario key that sets it.
struct TwinDraw {
  std::size_t index = 0;
  std::string preset;         // axis.preset
  double moving_mass_kg = 0;  // piston, rod, carriage and payload (payload = the rest)
  double payload_kg = 0;      // axis.payload_kg
  double friction_scale = 1;  // on the preset's friction.static_n, coulomb_n, viscous
  std::string valve_size;     // valve.size
  double supply_bar_gauge = 6;
  double inclination_deg = 0;  // 0 horizontal or 90 vertical (rod up)
  bool pressure_sensors = false;

  // The --set overrides that make this twin from any scenario of the twin's keys.
  std::vector<std::string> overrides() const;
};

// The ranges of the draw (issue "Commissioning"): total moving mass log-uniform in
// [0.2, 12] kg, friction scale log-uniform in [0.5, 2], valve sizes M5 to 1/4, supply
// uniform in [4, 7] bar gauge, horizontal or vertical and with or without pressure
// sensors with equal odds, the preset uniform over the reference axes.
inline constexpr double kCampaignMassMinKg = 0.2;
inline constexpr double kCampaignMassMaxKg = 12.0;
inline constexpr double kCampaignFrictionMin = 0.5;
inline constexpr double kCampaignFrictionMax = 2.0;
inline constexpr double kCampaignSupplyMinBar = 4.0;
inline constexpr double kCampaignSupplyMaxBar = 7.0;
std::span<const char* const> campaign_valve_sizes();

TwinDraw draw_twin(std::uint64_t seed, std::size_t index);

// A wiring fault the movement test must find, and the code it must give.
struct CampaignFault {
  const char* key;  // the scenario key set to true
  fw::commissioning::CommissioningError with_pressures;
  fw::commissioning::CommissioningError without_pressures;
};
std::span<const CampaignFault> campaign_faults();

// The moves the default law runs on every twin (a subset of the robustness grid's).
struct CampaignMove {
  double from_mm;
  double step_mm;
};
std::span<const CampaignMove> campaign_moves();

// The twin's true largest excursion from its start over a run's trace (column x_m).
double max_move_m(const Trace& trace);

// The ONE place an identified axis model becomes the unit's: its axis model (the unit
// copies it into the product law's), marked identified.
void apply_identified_model(const CommissioningResult& result, UnitParameters& params);

// A diagnostic of the campaign only (`--oracle`), never what the unit has: the law on the
// twin's identified model with some of its figures replaced by the twin's truth, so that
// the pass rate tells whether the identification or the law limits it. "true" replaces all
// of them: an upper bound on what any identification can give this law. The truth is the
// identification's own (sim/identify_run.cpp): the twin's moving mass, valve overlap and
// Coulomb friction, and its steady speed per command (the valve conductance scaled so that
// the model's K_v is it) or its own valve conductance (oracle_conductance).
enum OracleField : unsigned {
  oracle_mass = 1u,
  oracle_velocity_gain = 2u,
  oracle_overlap = 4u,
  oracle_friction = 8u,
  // The twin's own valve conductance instead of the one that gives the steady K_v: the
  // model's linearized K_v (both chambers at mid-pressure) is then about 37 % above what the
  // twin delivers per command in steady motion, but its force rate K_q is the twin's.
  oracle_conductance = 16u,
};
struct CampaignOracle {
  const char* name;   // in campaign.json and campaign.csv
  const char* label;  // in campaign.md
  unsigned fields;    // OracleField bits set to the truth
};
std::span<const CampaignOracle> campaign_oracles();

// `identified` with the oracle's fields set to the twin's truth (`identified_json`: the
// twin's identified.json, whose velocity_gain_m_s.true is the steady gain). An unfinished
// routine is returned unchanged.
CommissioningResult oracle_result(const CommissioningResult& identified,
                                  const nlohmann::json& identified_json, const Scenario& twin,
                                  unsigned fields);

struct CampaignOptions {
  std::size_t twins = 50;
  std::uint64_t seed = 1;
  unsigned jobs = 0;  // 0 = all cores
  bool faults = true;
  bool law = true;
  bool oracle = false;  // also the law on the diagnostic models (campaign_oracles())
  std::string twin_scenario = "scenarios/commissioning/campaign_twin.toml";
  std::string move_scenario = "scenarios/robustness/base/product_move.toml";
};

struct FaultOutcome {
  int error_code = 0;
  bool detected = false;
  double max_move_m = 0;  // the twin's true largest excursion from the start
};

struct MoveOutcome {
  bool pass = false;
  // Whether any controller can make the move on this twin (sim/move_feasibility.hpp: the
  // supply's force against load and friction); judged on the twin's truth, a label only.
  bool feasible = true;
  std::string failure;  // empty = pass
  nlohmann::json metrics;
};

struct TwinOutcome {
  TwinDraw draw;
  bool done = false;
  int error_code = 0;
  double duration_s = 0;
  double max_move_m = 0;             // the identification's largest excursion (soft-limit check)
  nlohmann::json identified;         // identified.json of this twin
  CommissioningResult result;        // the routine's own result (the model at full precision)
  std::vector<FaultOutcome> faults;  // per campaign_faults()
  std::vector<MoveOutcome> moves_identified;  // per campaign_moves()
  std::vector<MoveOutcome> moves_nominal;
  std::vector<std::vector<MoveOutcome>> moves_oracle;  // per campaign_oracles(), with --oracle
};

struct CampaignResult {
  CampaignOptions options;
  std::vector<TwinOutcome> twins;
  double wall_s = 0;
};

struct CampaignProgress {
  Progress identify;  // the identifications and fault cases
  Progress moves;     // the law's moves
};

// Checks both scenarios with the first twin's overrides first (a ScenarioError names the
// file and key); then runs.
CampaignResult run_campaign(const CampaignOptions& options, const CampaignProgress& progress = {});

}  // namespace servopneu::sim
