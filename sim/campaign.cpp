#include "sim/campaign.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <utility>

#include "plant/axis_params.hpp"
#include "sim/move_feasibility.hpp"
#include "sim/scenario_error.hpp"
#include "sim/sweep.hpp"
#include "sim/trace.hpp"

namespace servopneu::sim {

namespace {

using fw::commissioning::CommissioningError;

// SplitMix64 (Steele, Lea, Flood 2014): fully specified, so a seed gives the same twins on
// every platform (std::uniform_real_distribution is not specified bit for bit).
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, uniform()); }
  std::size_t below(std::size_t n) { return static_cast<std::size_t>(uniform() * n); }
  bool coin() { return (next() >> 63) != 0; }

 private:
  std::uint64_t state_;
};

double round_to(double value, double step) {
  return std::round(value / step) * step;
}

// The shortest text that reads back to the same double (the overrides carry the draw).
std::string toml_number(double value) {
  std::array<char, 32> buffer{};
  const auto r = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  std::string text(buffer.data(), r.ptr);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

constexpr const char* kValveSizes[] = {"MPYE-5-M5", "MPYE-5-1/8-LF", "MPYE-5-1/8-HF", "MPYE-5-1/4"};

constexpr CampaignFault kFaults[] = {
    {"faults.tubing_swapped", CommissioningError::tubing_swapped,
     CommissioningError::direction_reversed},
    {"faults.sensor_reversed", CommissioningError::sensor_reversed,
     CommissioningError::direction_reversed},
    {"faults.valve_disconnected", CommissioningError::valve_not_responding,
     CommissioningError::no_motion},
};

// Both directions, from one count to 25 mm, at mid-stroke and near both ends of the
// robustness grid (scenarios/robustness/product.toml).
constexpr CampaignMove kMoves[] = {
    {100.0, 25.0}, {100.0, -25.0}, {100.0, 1.0}, {100.0, -1.0},
    {100.0, 0.01}, {100.0, -0.01}, {30.0, 10.0}, {170.0, -10.0},
};

IdentifyOutcome identify(const Scenario& scenario, double& max_move) {
  Trace trace(identify_columns());
  IdentifyOutcome out = run_identify(scenario, trace);
  max_move = max_move_m(trace);
  return out;
}

constexpr CampaignOracle kOracles[] = {
    {"true", "true parameters (mass, K_v, overlap, friction)",
     oracle_mass | oracle_velocity_gain | oracle_overlap | oracle_friction},
    {"true_valve", "true parameters, the twin's own valve conductance",
     oracle_mass | oracle_conductance | oracle_overlap | oracle_friction},
    {"true_mass", "identified, the mass true", oracle_mass},
    {"identified_true_valve", "identified, the twin's own valve conductance", oracle_conductance},
    {"true_velocity_gain", "identified, K_v true", oracle_velocity_gain},
    {"true_overlap", "identified, the overlap true", oracle_overlap},
    {"true_friction", "identified, the friction true", oracle_friction},
};

// One move judged as a sweep judges its points (the same run, the same pass criterion).
MoveOutcome run_move(const Scenario& scenario) {
  SweepRun run = run_sweep_point(scenario);
  MoveOutcome m;
  m.feasible = move_feasibility(scenario).feasible;
  m.metrics = std::move(run.metrics);
  m.failure = std::move(run.failure);
  m.pass = m.failure.empty();
  return m;
}

std::vector<std::string> move_overrides(const TwinDraw& draw, const CampaignMove& move) {
  std::vector<std::string> o = draw.overrides();
  o.push_back("controller.law=\"product_smc\"");
  o.push_back("demand.from_mm=" + toml_number(move.from_mm));
  o.push_back("demand.to_mm=" + toml_number(round_to(move.from_mm + move.step_mm, 1e-6)));
  return o;
}

}  // namespace

double max_move_m(const Trace& trace) {
  const std::size_t x = trace.column_index("x_m");
  double start = 0, largest = 0;
  bool first = true;
  trace.for_each_row([&](const double* row) {
    if (first) start = row[x];
    first = false;
    largest = std::max(largest, std::fabs(row[x] - start));
  });
  return largest;
}

std::span<const char* const> campaign_valve_sizes() {
  return kValveSizes;
}
std::span<const CampaignFault> campaign_faults() {
  return kFaults;
}
std::span<const CampaignMove> campaign_moves() {
  return kMoves;
}
std::span<const CampaignOracle> campaign_oracles() {
  return kOracles;
}

CommissioningResult oracle_result(const CommissioningResult& identified,
                                  const nlohmann::json& identified_json, const Scenario& twin,
                                  unsigned fields) {
  CommissioningResult r = identified;
  if (r.status != fw::commissioning::CommissioningStatus::done) return r;
  auto& m = r.model;
  const auto twin_model = true_axis_model(twin);
  if (fields & oracle_mass) m.moving_mass_kg = twin_model.moving_mass_kg;
  if (fields & oracle_overlap) m.valve_overlap = twin_model.valve_overlap;
  if (fields & oracle_friction) {
    m.friction_n = twin_model.friction_n;
    m.static_friction_n = twin_model.static_friction_n;
  }
  if (fields & oracle_conductance) {
    m.valve_conductance_m3_per_s_pa = twin_model.valve_conductance_m3_per_s_pa;
  } else if (fields & oracle_velocity_gain) {
    // K_v is linear in the conductance (operating_point()): scale it to the twin's steady gain.
    const nlohmann::json& kv = identified_json["figures"]["velocity_gain_m_s"];
    const double truth = kv.value("true", 0.0), measured = kv.value("identified", 0.0);
    if (truth > 0 && measured > 0) m.valve_conductance_m3_per_s_pa *= truth / measured;
  }
  return r;
}

std::vector<std::string> TwinDraw::overrides() const {
  plant::AxisParams preset_params;
  plant::axis_preset(preset, preset_params);
  const auto& f = preset_params.friction;
  return {
      "axis.preset=\"" + preset + "\"",
      "axis.payload_kg=" + toml_number(payload_kg),
      "axis.inclination_deg=" + toml_number(inclination_deg),
      "friction.static_n=" + toml_number(round_to(f.static_n * friction_scale, 1e-3)),
      "friction.coulomb_n=" + toml_number(round_to(f.coulomb_n * friction_scale, 1e-3)),
      "friction.viscous_n_s_per_m=" +
          toml_number(round_to(f.viscous_n_s_per_m * friction_scale, 1e-3)),
      "valve.size=\"" + valve_size + "\"",
      "supply.pressure_bar_gauge=" + toml_number(supply_bar_gauge),
      std::string("sensor.pressure_sensors=") + (pressure_sensors ? "true" : "false"),
  };
}

TwinDraw draw_twin(std::uint64_t seed, std::size_t index) {
  // One stream per twin: twin i is the same whatever the campaign's size.
  SplitMix64 rng(seed * 0x9E3779B97F4A7C15ull + index);
  rng.next();
  TwinDraw d;
  d.index = index;
  const auto presets = plant::axis_preset_names();
  d.preset = presets[rng.below(presets.size())];
  plant::AxisParams p;
  plant::axis_preset(d.preset, p);
  const double mass = round_to(rng.log_uniform(kCampaignMassMinKg, kCampaignMassMaxKg), 1e-3);
  d.payload_kg = round_to(std::max(0.0, mass - p.cylinder.moving_mass_kg), 1e-3);
  d.moving_mass_kg = p.cylinder.moving_mass_kg + d.payload_kg;
  d.friction_scale = round_to(rng.log_uniform(kCampaignFrictionMin, kCampaignFrictionMax), 1e-3);
  d.valve_size = kValveSizes[rng.below(std::size(kValveSizes))];
  d.supply_bar_gauge = round_to(rng.uniform(kCampaignSupplyMinBar, kCampaignSupplyMaxBar), 0.01);
  d.inclination_deg = rng.coin() ? 90.0 : 0.0;
  d.pressure_sensors = rng.coin();
  return d;
}

void apply_identified_model(const CommissioningResult& result, UnitParameters& params) {
  if (result.status != fw::commissioning::CommissioningStatus::done) return;
  const auto& m = result.model;
  auto& to = params.axis_model.model;
  to.bore_m = static_cast<float>(m.bore_m);
  to.rod_m = static_cast<float>(m.rod_m);
  to.stroke_m = static_cast<float>(m.stroke_m);
  to.dead_volume_a_m3 = static_cast<float>(m.dead_volume_a_m3);
  to.dead_volume_b_m3 = static_cast<float>(m.dead_volume_b_m3);
  to.supply_pa = static_cast<float>(m.supply_pa);
  to.atmospheric_pa = static_cast<float>(m.atmospheric_pa);
  to.moving_mass_kg = static_cast<float>(m.moving_mass_kg);
  to.valve_overlap = static_cast<float>(m.valve_overlap);
  to.friction_n = static_cast<float>(m.friction_n);
  to.static_friction_n = static_cast<float>(m.static_friction_n);
  to.valve_conductance_m3_per_s_pa = static_cast<float>(m.valve_conductance_m3_per_s_pa);
  to.valve_critical_ratio = static_cast<float>(m.valve_critical_ratio);
  to.polytropic_index = static_cast<float>(m.polytropic_index);
  to.temperature_k = static_cast<float>(m.temperature_k);
  // As the unit marks a model its own routine measured: the data sheet no longer fills it.
  params.axis_model.identified = 1;
}

CampaignResult run_campaign(const CampaignOptions& options, const CampaignProgress& progress) {
  CampaignResult result;
  result.options = options;
  const std::size_t n = options.twins;
  result.twins.resize(n);
  for (std::size_t i = 0; i < n; ++i) result.twins[i].draw = draw_twin(options.seed, i);
  // Bad files or keys fail here, before anything runs.
  if (n > 0) {
    load_scenario(options.twin_scenario, result.twins[0].draw.overrides());
    if (options.law)
      load_scenario(options.move_scenario, move_overrides(result.twins[0].draw, kMoves[0]));
  }
  const auto start = std::chrono::steady_clock::now();

  // 1. Each twin as assembled, then with each fault: (1 + faults) runs per twin.
  const std::size_t per_twin = 1 + (options.faults ? std::size(kFaults) : 0);
  for (auto& t : result.twins) t.faults.resize(options.faults ? std::size(kFaults) : 0);
  run_in_parallel(
      n * per_twin, options.jobs,
      [&](std::size_t task) {
        TwinOutcome& t = result.twins[task / per_twin];
        const std::size_t which = task % per_twin;
        std::vector<std::string> overrides = t.draw.overrides();
        if (which > 0) overrides.push_back(std::string(kFaults[which - 1].key) + "=true");
        const Scenario scenario = load_scenario(options.twin_scenario, overrides);
        double moved = 0;
        const IdentifyOutcome out = identify(scenario, moved);
        if (which == 0) {
          t.done = out.result.status == fw::commissioning::CommissioningStatus::done;
          t.error_code = static_cast<int>(out.result.error);
          t.duration_s = out.identified.value("duration_s", 0.0);
          t.max_move_m = moved;
          t.identified = out.identified;
          t.result = out.result;
          return;
        }
        const CampaignFault& fault = kFaults[which - 1];
        FaultOutcome& f = t.faults[which - 1];
        f.error_code = static_cast<int>(out.result.error);
        f.detected = out.result.error ==
                     (t.draw.pressure_sensors ? fault.with_pressures : fault.without_pressures);
        f.max_move_m = moved;
      },
      progress.identify);

  // 2. The default law on every twin, with its identified model and with the nominal one
  // (and with --oracle the diagnostic models: slots 2 and on).
  if (options.law) {
    const std::size_t moves = std::size(kMoves);
    const std::size_t oracles = options.oracle ? std::size(kOracles) : 0;
    const std::size_t models = 2 + oracles;
    for (auto& t : result.twins) {
      t.moves_identified.resize(moves);
      t.moves_nominal.resize(moves);
      t.moves_oracle.assign(oracles, std::vector<MoveOutcome>(moves));
    }
    run_in_parallel(
        n * moves * models, options.jobs,
        [&](std::size_t task) {
          TwinOutcome& t = result.twins[task / (moves * models)];
          const std::size_t move = (task / models) % moves;
          const std::size_t model = task % models;
          Scenario scenario =
              load_scenario(options.move_scenario, move_overrides(t.draw, kMoves[move]));
          if (model == 1) {
            t.moves_nominal[move] = run_move(scenario);
            return;
          }
          MoveOutcome& slot =
              model == 0 ? t.moves_identified[move] : t.moves_oracle[model - 2][move];
          if (!t.done) {
            slot.failure = "not commissioned";
            slot.feasible = move_feasibility(scenario).feasible;
            return;
          }
          if (model == 0) {
            apply_identified_model(t.result, scenario.controller.unit);
          } else {
            const Scenario twin = load_scenario(options.twin_scenario, t.draw.overrides());
            apply_identified_model(
                oracle_result(t.result, t.identified, twin, kOracles[model - 2].fields),
                scenario.controller.unit);
          }
          slot = run_move(scenario);
        },
        progress.moves);
  }
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace servopneu::sim
