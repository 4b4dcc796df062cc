#pragma once
// The thesis's claims and how each is judged from measured metrics: claims.toml in a
// scenario folder names, per claim, the scenarios that play the subject and the baseline,
// the metric and the rule (docs/experiments.md). Scenario files stay pure scenarios.
#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace servopneu::sim::report {

struct ClaimCheck {
  std::vector<std::string> subjects;  // scenario names (path below the folder, no .toml)
  std::string baseline;               // for the comparing rules
  std::string metric;                 // a key of summary.json "metrics"
  std::string rule;
  double limit = 0;   // for the rules against a number
  std::string where;  // claims file:line
};

struct Claim {
  std::string id;
  std::string text;
  std::vector<ClaimCheck> checks;  // all must hold
};

struct ClaimsFile {
  std::string path;
  // The scenarios the folder should hold, in the thesis's order (the page's order).
  std::vector<std::string> experiments;
  // [captions]: what each experiment shows, by name (each must be listed in experiments).
  std::map<std::string, std::string> captions;
  std::vector<Claim> claims;
};

// The rules a check may use, with what each means (for messages and the docs).
const std::vector<std::pair<std::string, std::string>>& claim_rules();

// Throws ScenarioError naming the file, line and field.
ClaimsFile load_claims(const std::string& path);

// partly_reproduces: a check made for several configurations (subject = [...]) holds for
// some of them and fails for others, and no other check fails; the page says which.
// not_exercised: an A/B check (a subject_* rule) whose subject and baseline ran byte-identical
// traces, so the part the pair switches never acted on this move; it decides the claim
// before any other check (their figures are no evidence about that part).
enum class Verdict {
  reproduces,
  partly_reproduces,
  does_not_reproduce,
  not_judged,
  not_exercised,
};
const char* verdict_text(Verdict verdict);

// One subject of one check: holds, fails, or cannot be judged (nullopt), with the numbers.
struct SubjectOutcome {
  std::string subject;
  std::size_t check = 0;  // index into Claim::checks
  std::optional<bool> holds;
  std::string evidence;
  bool exercised = true;  // false: an A/B pair with identical traces (holds is nullopt)
};

struct ClaimOutcome {
  Verdict verdict = Verdict::not_judged;
  std::vector<std::string> evidence;     // one line per subject and check, with the numbers
  std::vector<SubjectOutcome> subjects;  // the same, as data: one per subject and check
  // Over the checks that name several configurations: how many of their subjects hold.
  std::size_t configurations = 0;
  std::size_t configurations_holding = 0;
};

// The metrics of a scenario by name; nullptr if it is missing or its run failed, with a
// reason in *why.
using MetricsLookup =
    std::function<const nlohmann::json*(const std::string& name, std::string* why)>;

// Whether two scenarios' runs wrote byte-identical traces (both ran); for the A/B checks.
using SameTraceLookup = std::function<bool(const std::string& a, const std::string& b)>;

// All checks must hold. A check that cannot be judged (a scenario missing, a metric null
// where a comparison needs it) leaves the claim not judged unless another check fails. A
// comparing check whose subject and baseline have identical traces (same_trace) is not
// exercised: it is not judged on a difference that cannot come from the part it switches.
ClaimOutcome judge_claim(const Claim& claim, const MetricsLookup& metrics_of,
                         const SameTraceLookup& same_trace = {});

}  // namespace servopneu::sim::report
