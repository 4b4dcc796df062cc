#pragma once
// The report's law comparison: every law choice of the unit (the sliding mode
// configurations, then the other laws, in the law bank's order) and the product law's
// ablations (each of its parts switched from its effective value to the other), all run on
// one robustness grid, one row of figures per law. Nothing here is a stored number: every
// figure, and which way an ablation switches, comes from this run.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/sweep.hpp"

namespace servopneu::sim::report {

// One row of the table: a law (controller.law) with optional one-value overrides.
struct LawVariant {
  std::string label;                   // "smc_fig13", "product_smc, end-game off"
  std::string law;                     // a law choice name
  std::vector<std::string> overrides;  // "controller.product_smc.endgame.enabled=0"
};

// The product law's switchable parts the ablation rows flip, by parameter object name: to
// their off value where the base runs with another value, else to their on value.
struct AblationPart {
  const char* object;  // "product_smc.endgame.enabled"
  const char* what;    // "end-game"
  // A switch, a gain or a time is off at 0; on at its default, or at 1 if that is 0. A
  // threshold has no "0 = off": it is off at the default of the object it replaced, and on at
  // its own default.
  const char* off_at_default_of = nullptr;  // "product_smc.endgame.rest_speed"
};
// The values a row sets, as scenario override text ("0", "1", "0.002").
std::string ablation_off_value(const AblationPart& part);
std::string ablation_on_value(const AblationPart& part);
// Whether the base's value of the part's object is its off value (as the f32 object holds it).
bool ablation_part_off(const AblationPart& part, double value);
const std::vector<AblationPart>& product_ablation_parts();

// Every law choice, then one product_smc row per ablation part, flipped from its value on
// the grid's base scenario (so a changed default changes the row, not a stored text).
std::vector<LawVariant> law_comparison_variants(const Grid& grid);

// The figures of one row, computed from its runs.
struct LawFigures {
  std::size_t runs = 0;
  std::size_t passed = 0;
  std::size_t within_one_count = 0;  // |final_error_counts| <= 1 (a failed run is not)
  std::size_t run_errors = 0;
  nlohmann::json overshoot_p95_mm;        // null if no run completed
  nlohmann::json abs_final_error_p95_mm;  // null if no run completed
};
LawFigures law_figures(const SweepResult& result);

struct LawComparisonRow {
  LawVariant variant;
  SweepResult result;
  LawFigures figures;
};

struct LawComparison {
  std::string grid_file;
  std::size_t points = 0;  // per law
  std::vector<LawComparisonRow> rows;
  double wall_s = 0;
};

// Checks every row's points (load_scenario on each; throws ScenarioError naming the row)
// before anything runs.
struct PreparedLawComparison {
  Grid grid;
  std::vector<LawVariant> variants;
  std::vector<std::vector<SweepPoint>> points;  // one list per variant
};
PreparedLawComparison prepare_law_comparison(const std::string& grid_path);

LawComparison run_law_comparison(PreparedLawComparison prepared, unsigned jobs,
                                 const Progress& progress = {});

// law_comparison.csv: one row per law, the figures above.
std::string law_comparison_csv(const LawComparison& comparison);

// The page's section (HTML), naming the grid and where the full-grid figures are.
std::string law_comparison_section(const LawComparison& comparison);

}  // namespace servopneu::sim::report
