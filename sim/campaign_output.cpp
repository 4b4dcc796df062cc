#include "sim/campaign_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "sim/output_files.hpp"

namespace servopneu::sim {

namespace {

// The figure's {identified, true, relative_error} of one twin; null when not identified.
nlohmann::json figure_of(const TwinOutcome& t, const CampaignFigure& f) {
  if (!t.done || !t.identified.contains("figures")) return nullptr;
  const auto& figures = t.identified["figures"];
  if (!figures.contains(f.key)) return nullptr;
  const auto& j = figures[f.key];
  if (f.point < 0) return j;
  if (!j.is_array() || static_cast<int>(j.size()) <= f.point) return nullptr;
  return j[static_cast<std::size_t>(f.point)];
}

std::optional<double> relative_error(const TwinOutcome& t, const CampaignFigure& f) {
  const auto j = figure_of(t, f);
  if (!j.is_object() || !j.contains("relative_error") || !j["relative_error"].is_number())
    return std::nullopt;
  return j["relative_error"].get<double>();
}

const CampaignFigure& figure_named(const char* name) {
  for (const auto& f : campaign_figures())
    if (std::string(f.name) == name) return f;
  throw std::logic_error(std::string("campaign: no figure ") + name);
}

bool considered(const TwinOutcome& t, GoalTwins twins) {
  switch (twins) {
    case GoalTwins::with_pressures:
      return t.draw.pressure_sensors;
    case GoalTwins::without_pressures:
      return !t.draw.pressure_sensors;
    case GoalTwins::all:
      break;
  }
  return true;
}

// min / median / max of |e| over the twins that have the figure.
nlohmann::json spread(std::vector<double> abs_errors) {
  if (abs_errors.empty()) return {{"count", 0}};
  return {{"count", abs_errors.size()},
          {"min", *std::min_element(abs_errors.begin(), abs_errors.end())},
          {"median", *percentile(abs_errors, 50)},
          {"max", *std::max_element(abs_errors.begin(), abs_errors.end())}};
}

std::string pct(double share) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f %%", 100.0 * share);
  return b;
}

std::string num(double v, const char* format = "%.3g") {
  char b[32];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::size_t passes(const std::vector<MoveOutcome>& moves) {
  return static_cast<std::size_t>(
      std::count_if(moves.begin(), moves.end(), [](const MoveOutcome& m) { return m.pass; }));
}

std::size_t feasible_passes(const std::vector<MoveOutcome>& moves) {
  return static_cast<std::size_t>(std::count_if(
      moves.begin(), moves.end(), [](const MoveOutcome& m) { return m.pass && m.feasible; }));
}

// The moves any controller can make (judged on the twin's truth; the same for every model).
std::size_t feasible_moves(const TwinOutcome& t) {
  return static_cast<std::size_t>(std::count_if(t.moves_nominal.begin(), t.moves_nominal.end(),
                                                [](const MoveOutcome& m) { return m.feasible; }));
}

// One axis model's moves over all twins: passes, and passes among the feasible moves.
nlohmann::json law_rates(const std::vector<TwinOutcome>& twins,
                         const std::vector<MoveOutcome>& (*moves_of)(const TwinOutcome&,
                                                                     std::size_t),
                         std::size_t which) {
  std::size_t moves = 0, pass = 0, feasible = 0, pass_feasible = 0;
  for (const auto& t : twins) {
    const auto& m = moves_of(t, which);
    moves += m.size();
    pass += passes(m);
    feasible += feasible_moves(t);
    pass_feasible += feasible_passes(m);
  }
  const auto rate = [](std::size_t a, std::size_t b) {
    return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0;
  };
  return {{"moves", moves},
          {"pass", pass},
          {"pass_rate", rate(pass, moves)},
          {"feasible_moves", feasible},
          {"pass_feasible", pass_feasible},
          {"pass_rate_feasible", rate(pass_feasible, feasible)}};
}

const std::vector<MoveOutcome>& identified_moves(const TwinOutcome& t, std::size_t) {
  return t.moves_identified;
}
const std::vector<MoveOutcome>& nominal_moves(const TwinOutcome& t, std::size_t) {
  return t.moves_nominal;
}
const std::vector<MoveOutcome>& oracle_moves(const TwinOutcome& t, std::size_t k) {
  return t.moves_oracle[k];
}

bool ran_oracles(const CampaignResult& result) {
  return !result.twins.empty() && !result.twins[0].moves_oracle.empty();
}

}  // namespace

const std::vector<CampaignFigure>& campaign_figures() {
  static const std::vector<CampaignFigure> figures{
      {"moving_mass_kg", "moving_mass_kg", -1, false},
      {"valve_overlap", "valve_overlap", -1, false},
      {"velocity_gain_positive_m_s", "velocity_gain_positive_m_s", -1, false},
      {"velocity_gain_negative_m_s", "velocity_gain_negative_m_s", -1, false},
      {"natural_frequency_1_rad_s", "natural_frequency", 0, false},
      {"natural_frequency_2_rad_s", "natural_frequency", 1, false},
      {"natural_frequency_3_rad_s", "natural_frequency", 2, false},
      {"valve_conductance_m3_per_s_pa", "valve_conductance_m3_per_s_pa", -1, false},
      {"breakaway_friction_n", "breakaway_friction_n", -1, false},
      {"coulomb_friction_n", "coulomb_friction_n", -1, true},
      {"viscous_friction_n_s_per_m", "viscous_friction_n_s_per_m", -1, true},
  };
  return figures;
}

const std::vector<CampaignGoal>& campaign_goals() {
  static const std::vector<CampaignGoal> goals{
      {"overlap within 20 %", {"valve_overlap"}, 0.20, GoalTwins::all},
      {"velocity gain within 15 % (both directions)",
       {"velocity_gain_positive_m_s", "velocity_gain_negative_m_s"},
       0.15,
       GoalTwins::all},
      {"natural frequency within 10 % (all three positions)",
       {"natural_frequency_1_rad_s", "natural_frequency_2_rad_s", "natural_frequency_3_rad_s"},
       0.10,
       GoalTwins::all},
      {"mass within 20 % (pressure sensors)", {"moving_mass_kg"}, 0.20, GoalTwins::with_pressures},
      {"mass within 20 % (no pressure sensors; not a goal)",
       {"moving_mass_kg"},
       0.20,
       GoalTwins::without_pressures},
  };
  return goals;
}

const std::vector<std::string>& campaign_columns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c{
        "index",      "preset",           "moving_mass_kg",  "payload_kg",       "friction_scale",
        "valve_size", "supply_bar_gauge", "inclination_deg", "pressure_sensors", "status",
        "error_code", "duration_s",       "max_move_mm"};
    for (const auto& f : campaign_figures())
      for (const char* part : {"_identified", "_true", "_rel_error"})
        c.push_back(std::string(f.name) + part);
    for (const auto& fault : campaign_faults()) {
      const std::string name = std::string(fault.key).substr(std::string("faults.").size());
      for (const char* part : {"_code", "_detected", "_max_move_mm"}) c.push_back(name + part);
    }
    c.push_back("moves");
    c.push_back("moves_feasible");
    c.push_back("law_pass_identified");
    c.push_back("law_pass_nominal");
    // Diagnostic (--oracle; empty without it): the law on the truth-replaced models.
    for (const auto& o : campaign_oracles()) c.push_back(std::string("law_pass_oracle_") + o.name);
    return c;
  }();
  return columns;
}

std::string campaign_csv(const CampaignResult& result) {
  std::string out;
  const auto& columns = campaign_columns();
  for (std::size_t i = 0; i < columns.size(); ++i) out += (i ? "," : "") + columns[i];
  out += "\n";
  for (const auto& t : result.twins) {
    const auto& d = t.draw;
    std::vector<std::string> row{std::to_string(d.index),
                                 d.preset,
                                 csv_value(d.moving_mass_kg),
                                 csv_value(d.payload_kg),
                                 csv_value(d.friction_scale),
                                 csv_field(d.valve_size),
                                 csv_value(d.supply_bar_gauge),
                                 csv_value(d.inclination_deg),
                                 d.pressure_sensors ? "true" : "false",
                                 t.done ? "done" : "error",
                                 std::to_string(t.error_code),
                                 csv_value(t.duration_s),
                                 csv_value(t.max_move_m * 1e3)};
    for (const auto& f : campaign_figures()) {
      const auto j = figure_of(t, f);
      for (const char* key : {"identified", "true", "relative_error"})
        row.push_back(j.is_object() && j.contains(key) ? csv_value(j[key]) : std::string());
    }
    for (std::size_t k = 0; k < campaign_faults().size(); ++k) {
      if (k < t.faults.size()) {
        row.push_back(std::to_string(t.faults[k].error_code));
        row.push_back(t.faults[k].detected ? "true" : "false");
        row.push_back(csv_value(t.faults[k].max_move_m * 1e3));
      } else {
        row.insert(row.end(), {"", "", ""});
      }
    }
    row.push_back(std::to_string(t.moves_nominal.size()));
    row.push_back(std::to_string(feasible_moves(t)));
    row.push_back(std::to_string(passes(t.moves_identified)));
    row.push_back(std::to_string(passes(t.moves_nominal)));
    for (std::size_t k = 0; k < campaign_oracles().size(); ++k)
      row.push_back(k < t.moves_oracle.size() ? std::to_string(passes(t.moves_oracle[k]))
                                              : std::string());
    for (std::size_t i = 0; i < row.size(); ++i) out += (i ? "," : "") + row[i];
    out += "\n";
  }
  return out;
}

nlohmann::json campaign_summary(const CampaignResult& result) {
  const auto& twins = result.twins;
  nlohmann::json s;
  s["twins"] = twins.size();
  s["seed"] = result.options.seed;
  s["wall_s"] = result.wall_s;
  s["commissioned"] = std::count_if(twins.begin(), twins.end(), [](auto& t) { return t.done; });
  s["with_pressure_sensors"] =
      std::count_if(twins.begin(), twins.end(), [](auto& t) { return t.draw.pressure_sensors; });
  double identify_max_move = 0;
  for (const auto& t : twins) identify_max_move = std::max(identify_max_move, t.max_move_m);
  s["identification_max_move_mm"] = identify_max_move * 1e3;

  nlohmann::json goals = nlohmann::json::array();
  for (const auto& g : campaign_goals()) {
    std::size_t n = 0, within = 0;
    std::vector<double> worst;
    for (const auto& t : twins) {
      if (!considered(t, g.twins)) continue;
      ++n;
      double e = 0;
      bool have = true;
      for (const char* name : g.figures) {
        const auto r = relative_error(t, figure_named(name));
        if (!r) {
          have = false;
          break;
        }
        e = std::max(e, std::fabs(*r));
      }
      if (!have) continue;  // not identified: counts against the goal
      worst.push_back(e);
      if (e <= g.limit) ++within;
    }
    goals.push_back({{"goal", g.label},
                     {"limit", g.limit},
                     {"twins", n},
                     {"within", within},
                     {"share", n ? static_cast<double>(within) / n : 0.0},
                     {"abs_error", spread(worst)}});
  }
  s["goals"] = goals;

  nlohmann::json figures = nlohmann::json::object();
  for (const auto& f : campaign_figures()) {
    std::vector<double> e;
    for (const auto& t : twins)
      if (const auto r = relative_error(t, f)) e.push_back(std::fabs(*r));
    figures[f.name] = spread(e);
  }
  s["figures"] = figures;

  nlohmann::json faults = nlohmann::json::array();
  for (std::size_t k = 0; k < campaign_faults().size(); ++k) {
    std::size_t n = 0, detected = 0, beyond = 0;
    double largest = 0;
    for (const auto& t : twins) {
      if (k >= t.faults.size()) continue;
      ++n;
      if (t.faults[k].detected) ++detected;
      if (t.faults[k].max_move_m > 2e-3) ++beyond;
      largest = std::max(largest, t.faults[k].max_move_m);
    }
    faults.push_back({{"fault", campaign_faults()[k].key},
                      {"twins", n},
                      {"detected", detected},
                      {"share", n ? static_cast<double>(detected) / n : 0.0},
                      {"moves_beyond_2mm", beyond},
                      {"max_move_mm", largest * 1e3}});
  }
  s["faults"] = faults;

  const nlohmann::json id = law_rates(twins, identified_moves, 0);
  const nlohmann::json nom = law_rates(twins, nominal_moves, 0);
  s["law"] = {{"law", "product_smc"},
              {"criterion", kPassCriterion},
              {"moves_per_twin", campaign_moves().size()},
              {"moves", id["moves"]},
              {"feasible_moves", nom["feasible_moves"]},
              {"pass_identified", id["pass"]},
              {"pass_rate_identified", id["pass_rate"]},
              {"pass_identified_feasible", id["pass_feasible"]},
              {"pass_rate_identified_feasible", id["pass_rate_feasible"]},
              {"pass_nominal", nom["pass"]},
              {"pass_rate_nominal", nom["pass_rate"]},
              {"pass_nominal_feasible", nom["pass_feasible"]},
              {"pass_rate_nominal_feasible", nom["pass_rate_feasible"]}};
  if (ran_oracles(result)) {
    nlohmann::json oracles = nlohmann::json::array();
    for (std::size_t k = 0; k < campaign_oracles().size(); ++k) {
      nlohmann::json o = law_rates(twins, oracle_moves, k);
      o["model"] = campaign_oracles()[k].name;
      o["label"] = campaign_oracles()[k].label;
      oracles.push_back(o);
    }
    s["law"]["oracle"] = {
        {"note",
         "diagnostic of the campaign only: the law given (some of) the twin's true parameters, "
         "never what the unit has; \"true\" is an upper bound on what identification can give"},
        {"models", oracles}};
  }
  return s;
}

namespace {

// Per twin where the law missed a move on its identified model: which identified figure is
// off, and how the law does once each is the truth (the --oracle diagnostic).
std::string failed_twins_markdown(const CampaignResult& result) {
  std::string md =
      "\n### Twins where the law missed a move on the identified model\n\n| # | preset | mass kg "
      "| valve | incl. | p | mass err | K_v err | w_n err (worst) | feasible | identified | "
      "nominal";
  for (const auto& o : campaign_oracles()) md += std::string(" | ") + o.name;
  md += " | failures (identified) |\n|---|---|---|---|---|---|---|---|---|---|---|---";
  for (std::size_t k = 0; k < campaign_oracles().size(); ++k) md += "|---";
  md += "|---|\n";
  for (const auto& t : result.twins) {
    if (passes(t.moves_identified) == t.moves_identified.size()) continue;
    const auto& d = t.draw;
    const auto err = [&](const char* name) {
      const auto r = relative_error(t, figure_named(name));
      return r ? num(100 * *r, "%+.0f") + " %" : std::string("-");
    };
    const auto kv = [&] {
      if (!t.done || !t.identified.contains("figures")) return std::string("-");
      const auto& j = t.identified["figures"]["velocity_gain_m_s"];
      return j["relative_error"].is_number()
                 ? num(100 * j["relative_error"].get<double>(), "%+.0f") + " %"
                 : std::string("-");
    };
    double worst_wn = 0;
    for (const char* name :
         {"natural_frequency_1_rad_s", "natural_frequency_2_rad_s", "natural_frequency_3_rad_s"})
      if (const auto r = relative_error(t, figure_named(name)))
        if (std::fabs(*r) > std::fabs(worst_wn)) worst_wn = *r;
    std::string failures;
    for (std::size_t m = 0; m < t.moves_identified.size(); ++m) {
      if (t.moves_identified[m].pass) continue;
      const auto& move = campaign_moves()[m];
      failures += num(move.from_mm, "%g") + (move.step_mm > 0 ? "+" : "") +
                  num(move.step_mm, "%g") + ": " + t.moves_identified[m].failure + "; ";
    }
    md += "| " + std::to_string(d.index) + " | " + d.preset + " | " + num(d.moving_mass_kg) +
          " | " + d.valve_size + " | " + num(d.inclination_deg) + " | " +
          (d.pressure_sensors ? "yes" : "no") + " | " + err("moving_mass_kg") + " | " + kv() +
          " | " + num(100 * worst_wn, "%+.0f") + " % | " + std::to_string(feasible_moves(t)) +
          " | " + std::to_string(passes(t.moves_identified)) + " | " +
          std::to_string(passes(t.moves_nominal));
    for (const auto& o : t.moves_oracle) md += " | " + std::to_string(passes(o));
    md += " | " + failures + " |\n";
  }
  return md;
}

}  // namespace

std::string campaign_markdown(const CampaignResult& result, const nlohmann::json& s) {
  std::string md = "# Commissioning campaign\n\n";
  md += std::to_string(result.twins.size()) + " twins, seed " +
        std::to_string(result.options.seed) + "; " + s["commissioned"].dump() + " commissioned, " +
        s["with_pressure_sensors"].dump() +
        " with pressure sensors; the identification moved the piston within the soft "
        "limits (largest excursion " +
        num(s["identification_max_move_mm"].get<double>(), "%.1f") + " mm from the start).\n\n";
  md +=
      "## Accuracy against the goals\n\n| goal | twins | within | share | |error| min | median "
      "| max |\n|---|---|---|---|---|---|---|\n";
  for (const auto& g : s["goals"]) {
    const auto& e = g["abs_error"];
    const bool any = e["count"].get<std::size_t>() > 0;
    md += "| " + g["goal"].get<std::string>() + " | " + g["twins"].dump() + " | " +
          g["within"].dump() + " | " + pct(g["share"].get<double>()) + " | " +
          (any ? pct(e["min"].get<double>()) + " | " + pct(e["median"].get<double>()) + " | " +
                     pct(e["max"].get<double>())
               : std::string("| |")) +
          " |\n";
  }
  md += "\nA twin without the figure (the routine stopped) counts against the goal.\n\n";
  md +=
      "## Installation faults\n\n| fault | twins | right code | share | moves beyond 2 mm | "
      "largest move |\n|---|---|---|---|---|---|\n";
  for (const auto& f : s["faults"])
    md += "| " + f["fault"].get<std::string>() + " | " + f["twins"].dump() + " | " +
          f["detected"].dump() + " | " + pct(f["share"].get<double>()) + " | " +
          f["moves_beyond_2mm"].dump() + " | " + num(f["max_move_mm"].get<double>(), "%.2f") +
          " mm |\n";
  const auto& law = s["law"];
  md += "\n## The default law (product_smc) on the twins\n\n" +
        std::to_string(law["moves_per_twin"].get<std::size_t>()) +
        " moves per twin; pass: " + law["criterion"].get<std::string>() +
        ".\n\n| axis model | moves | pass | rate | feasible moves | pass | rate over feasible "
        "|\n|---|---|---|---|---|---|---|\n";
  const auto law_row = [&](const std::string& label, std::size_t pass, double rate,
                           std::size_t pass_feasible, double rate_feasible) {
    md += "| " + label + " | " + law["moves"].dump() + " | " + std::to_string(pass) + " | " +
          pct(rate) + " | " + law["feasible_moves"].dump() + " | " + std::to_string(pass_feasible) +
          " | " + pct(rate_feasible) + " |\n";
  };
  law_row("identified (each twin its own)", law["pass_identified"].get<std::size_t>(),
          law["pass_rate_identified"].get<double>(),
          law["pass_identified_feasible"].get<std::size_t>(),
          law["pass_rate_identified_feasible"].get<double>());
  law_row("nominal (data sheet, uncommissioned)", law["pass_nominal"].get<std::size_t>(),
          law["pass_rate_nominal"].get<double>(), law["pass_nominal_feasible"].get<std::size_t>(),
          law["pass_rate_nominal_feasible"].get<double>());
  if (law.contains("oracle"))
    for (const auto& o : law["oracle"]["models"])
      law_row("diagnostic: " + o["label"].get<std::string>(), o["pass"].get<std::size_t>(),
              o["pass_rate"].get<double>(), o["pass_feasible"].get<std::size_t>(),
              o["pass_rate_feasible"].get<double>());
  md +=
      "\nA move is feasible when the supply's force can bring the piston to the target and hold "
      "it there against its load and friction (sim/move_feasibility.hpp, on the twin's truth).";
  if (law.contains("oracle"))
    md +=
        " The diagnostic rows are the campaign's only: the law on the twin's identified model "
        "with the named figures replaced by the twin's truth (never what the unit has; the "
        "true-parameter row is an upper bound on what identification can give this law).";
  md += "\n";
  if (ran_oracles(result)) md += failed_twins_markdown(result);
  md +=
      "\n## Every twin\n\n| # | preset | mass kg | friction | valve | bar | incl. | p | status | "
      "mass err | overlap err | K_v+ err | K_v- err | w_n errs | faults | law id/nom |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : result.twins) {
    const auto& d = t.draw;
    const auto err = [&](const char* name) {
      const auto r = relative_error(t, figure_named(name));
      return r ? num(100 * *r, "%+.1f") + " %" : std::string("-");
    };
    std::string faults;
    for (const auto& f : t.faults)
      faults += (f.detected ? "ok " : "MISS ") + num(f.max_move_m * 1e3, "%.1f") + "mm; ";
    md += "| " + std::to_string(d.index) + " | " + d.preset + " | " + num(d.moving_mass_kg) +
          " | " + num(d.friction_scale) + " | " + d.valve_size + " | " + num(d.supply_bar_gauge) +
          " | " + num(d.inclination_deg) + " | " + (d.pressure_sensors ? "yes" : "no") + " | " +
          (t.done ? std::string("done") : "error " + std::to_string(t.error_code)) + " | " +
          err("moving_mass_kg") + " | " + err("valve_overlap") + " | " +
          err("velocity_gain_positive_m_s") + " | " + err("velocity_gain_negative_m_s") + " | " +
          err("natural_frequency_1_rad_s") + ", " + err("natural_frequency_2_rad_s") + ", " +
          err("natural_frequency_3_rad_s") + " | " + faults + " | " +
          std::to_string(passes(t.moves_identified)) + "/" +
          std::to_string(passes(t.moves_nominal)) + " of " +
          std::to_string(t.moves_nominal.size()) + " |\n";
  }
  return md;
}

void write_campaign(const std::string& dir, const CampaignResult& result) {
  ensure_output_dir(dir);
  const nlohmann::json summary = campaign_summary(result);
  nlohmann::json all = summary;
  nlohmann::json twins = nlohmann::json::array();
  for (const auto& t : result.twins) {
    nlohmann::json j;
    j["index"] = t.draw.index;
    j["overrides"] = t.draw.overrides();
    j["identified"] = t.identified;
    j["max_move_mm"] = t.max_move_m * 1e3;
    nlohmann::json faults = nlohmann::json::array();
    for (std::size_t k = 0; k < t.faults.size(); ++k)
      faults.push_back({{"fault", campaign_faults()[k].key},
                        {"error_code", t.faults[k].error_code},
                        {"detected", t.faults[k].detected},
                        {"max_move_mm", t.faults[k].max_move_m * 1e3}});
    j["faults"] = faults;
    nlohmann::json moves = nlohmann::json::array();
    for (std::size_t m = 0; m < t.moves_nominal.size(); ++m) {
      const auto& move = campaign_moves()[m];
      moves.push_back(
          {{"from_mm", move.from_mm},
           {"step_mm", move.step_mm},
           {"identified", t.moves_identified[m].failure.empty() ? std::string("pass")
                                                                : t.moves_identified[m].failure},
           {"nominal",
            t.moves_nominal[m].failure.empty() ? std::string("pass") : t.moves_nominal[m].failure},
           {"feasible", t.moves_nominal[m].feasible}});
      for (std::size_t k = 0; k < t.moves_oracle.size(); ++k)
        moves.back()[std::string("oracle_") + campaign_oracles()[k].name] =
            t.moves_oracle[k][m].failure.empty() ? std::string("pass")
                                                 : t.moves_oracle[k][m].failure;
    }
    j["moves"] = moves;
    twins.push_back(j);
  }
  all["twin_results"] = twins;
  write_file_atomically(dir + "/campaign.csv", campaign_csv(result));
  write_file_atomically(dir + "/campaign.json", all.dump(2) + "\n");
  write_file_atomically(dir + "/campaign.md", campaign_markdown(result, summary));
}

}  // namespace servopneu::sim
