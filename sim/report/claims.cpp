#include "sim/report/claims.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include <toml++/toml.h>

#include "sim/scenario_error.hpp"
#include "sim/sweep.hpp"

namespace servopneu::sim::report {

namespace {

std::string line_of(const std::string& file, const toml::node& node) {
  return file + ":" + std::to_string(node.source().begin.line);
}

bool compares(const std::string& rule) {
  return rule.starts_with("subject_");
}
bool against_limit(const std::string& rule) {
  return rule == "abs_at_most" || rule == "below" || rule == "above";
}

std::string number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

std::string shown(const nlohmann::json& v) {
  if (v.is_null()) return "null";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number()) return number(v.get<double>());
  return v.dump();
}

std::string string_field(const std::string& file, const toml::table& table, const char* name,
                         bool required) {
  const toml::node* node = table.get(name);
  if (!node) {
    if (required)
      throw ScenarioError(line_of(file, table) + ": [[claim]] needs " + name + " = \"...\"");
    return {};
  }
  const auto* text = node->as_string();
  if (!text) throw ScenarioError(line_of(file, *node) + ": " + name + " must be a string");
  return text->get();
}

ClaimCheck read_check(const std::string& file, const toml::table& table) {
  static const std::vector<std::string> known = {"subject", "baseline", "metric", "rule",
                                                 "limit",   "id",       "text",   "check"};
  for (const auto& [name, node] : table) {
    if (std::find(known.begin(), known.end(), std::string(name.str())) == known.end())
      throw ScenarioError(line_of(file, node) + ": unknown claim field '" +
                          std::string(name.str()) +
                          "'; allowed: id, text, subject, baseline, metric, rule, limit, check");
  }
  ClaimCheck check;
  check.where = line_of(file, table);
  const toml::node* subject = table.get("subject");
  if (!subject) throw ScenarioError(check.where + ": a claim check needs subject = \"scenario\"");
  if (const auto* one = subject->as_string()) {
    check.subjects.push_back(one->get());
  } else if (const auto* many = subject->as_array(); many && !many->empty()) {
    for (const auto& element : *many) {
      const auto* text = element.as_string();
      if (!text) throw ScenarioError(line_of(file, element) + ": subject must list scenario names");
      check.subjects.push_back(text->get());
    }
  } else {
    throw ScenarioError(line_of(file, *subject) +
                        ": subject must be a scenario name or a non-empty list of them");
  }
  check.metric = string_field(file, table, "metric", true);
  const auto& keys = metric_keys();
  if (std::find(keys.begin(), keys.end(), check.metric) == keys.end()) {
    std::string list;
    for (const auto& k : keys) list += (list.empty() ? "" : ", ") + k;
    throw ScenarioError(check.where + ": unknown metric '" + check.metric + "'; allowed: " + list);
  }
  check.rule = string_field(file, table, "rule", true);
  const auto& rules = claim_rules();
  if (std::none_of(rules.begin(), rules.end(),
                   [&](const auto& r) { return r.first == check.rule; })) {
    std::string list;
    for (const auto& r : rules) list += (list.empty() ? "" : ", ") + r.first;
    throw ScenarioError(check.where + ": unknown rule '" + check.rule + "'; allowed: " + list);
  }
  check.baseline = string_field(file, table, "baseline", compares(check.rule));
  if (against_limit(check.rule)) {
    const toml::node* limit = table.get("limit");
    const auto value = limit ? limit->value<double>() : std::nullopt;
    if (!value || !std::isfinite(*value))
      throw ScenarioError(check.where + ": rule " + check.rule + " needs limit = <number>");
    check.limit = *value;
  }
  return check;
}

// One subject against one check: true/false if judged, nullopt if it cannot be.
std::optional<bool> judge_subject(const ClaimCheck& check, const std::string& subject,
                                  const MetricsLookup& metrics_of, std::string& evidence) {
  std::string why;
  const nlohmann::json* metrics = metrics_of(subject, &why);
  if (!metrics) {
    evidence = subject + ": " + why;
    return std::nullopt;
  }
  const nlohmann::json value = metrics->value(check.metric, nlohmann::json());
  std::string lhs = subject + ": " + check.metric + " = " + shown(value);
  // A count is 10 um on one sensor and 1 um on another: say the length as well.
  if (check.metric == "final_error_counts" && metrics->contains("final_error_mm") &&
      (*metrics)["final_error_mm"].is_number())
    lhs += " (" + number((*metrics)["final_error_mm"].get<double>() * 1e3) + " um)";
  const std::string& rule = check.rule;
  if (rule == "is_true" || rule == "is_false") {
    if (!value.is_boolean()) {
      evidence = lhs + " (not a true/false figure)";
      return std::nullopt;
    }
    const bool holds = value.get<bool>() == (rule == "is_true");
    evidence = lhs + (rule == "is_true" ? ", must be true" : ", must be false");
    return holds;
  }
  if (against_limit(rule)) {
    const char* op = rule == "abs_at_most" ? "|x| <= " : (rule == "below" ? "x < " : "x > ");
    evidence = lhs + ", must be " + op + number(check.limit);
    // A figure that does not exist (never settled, never rose) does not meet a bound.
    if (!value.is_number()) return false;
    const double x = value.get<double>();
    if (rule == "abs_at_most") return std::abs(x) <= check.limit;
    return rule == "below" ? x < check.limit : x > check.limit;
  }
  const nlohmann::json* base = metrics_of(check.baseline, &why);
  if (!base) {
    evidence = lhs + "; baseline " + check.baseline + ": " + why;
    return std::nullopt;
  }
  const nlohmann::json other = base->value(check.metric, nlohmann::json());
  const char* op = rule == "subject_greater" ? " > " : (rule == "subject_less" ? " < " : " |<| ");
  evidence = lhs + ", must be" + op + check.baseline + ": " + shown(other);
  if (!value.is_number() || !other.is_number()) return std::nullopt;
  const double a = value.get<double>(), b = other.get<double>();
  if (rule == "subject_greater") return a > b;
  if (rule == "subject_less") return a < b;
  return std::abs(a) < std::abs(b);
}

}  // namespace

const std::vector<std::pair<std::string, std::string>>& claim_rules() {
  static const std::vector<std::pair<std::string, std::string>> rules = {
      {"abs_at_most", "|metric| <= limit for every subject"},
      {"below", "metric < limit for every subject (null fails)"},
      {"above", "metric > limit for every subject (null fails)"},
      {"is_true", "the metric (settled) is true for every subject"},
      {"is_false", "the metric (settled) is false for every subject"},
      {"subject_greater", "metric(subject) > metric(baseline)"},
      {"subject_less", "metric(subject) < metric(baseline)"},
      {"subject_abs_less", "|metric(subject)| < |metric(baseline)|"},
  };
  return rules;
}

const char* verdict_text(Verdict verdict) {
  switch (verdict) {
    case Verdict::reproduces:
      return "reproduces";
    case Verdict::partly_reproduces:
      return "partly reproduces";
    case Verdict::does_not_reproduce:
      return "does not reproduce";
    case Verdict::not_judged:
      return "not judged";
    case Verdict::not_exercised:
      return "not exercised";
  }
  return "not judged";
}

ClaimsFile load_claims(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw ScenarioError(path + ": cannot read the claims file (no such file)");
  toml::table root;
  try {
    root = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(path + ":" + std::to_string(e.source().begin.line) +
                        ": TOML syntax error: " + std::string(e.description()));
  }
  ClaimsFile file;
  file.path = path;
  for (const auto& [name, node] : root) {
    const std::string key(name.str());
    if (key == "experiments") {
      const auto* list = node.as_array();
      if (!list) throw ScenarioError(line_of(path, node) + ": experiments must list names");
      for (const auto& element : *list) {
        const auto* text = element.as_string();
        if (!text) throw ScenarioError(line_of(path, element) + ": experiments must list names");
        file.experiments.push_back(text->get());
      }
    } else if (key == "captions") {
      const auto* table = node.as_table();
      if (!table)
        throw ScenarioError(line_of(path, node) + ": write captions as [captions] name = \"...\"");
      for (const auto& [caption_name, caption] : *table) {
        const auto* text = caption.as_string();
        if (!text)
          throw ScenarioError(line_of(path, caption) + ": caption of '" +
                              std::string(caption_name.str()) + "' must be a string");
        file.captions[std::string(caption_name.str())] = text->get();
      }
    } else if (key == "claim") {
      const auto* list = node.as_array();
      if (!list) throw ScenarioError(line_of(path, node) + ": write each claim as [[claim]]");
      for (const auto& element : *list) {
        const auto* table = element.as_table();
        if (!table) throw ScenarioError(line_of(path, element) + ": write each claim as [[claim]]");
        Claim claim;
        claim.id = string_field(path, *table, "id", true);
        claim.text = string_field(path, *table, "text", true);
        // A claim is one check written in place, and/or a list of [[claim.check]].
        if (table->contains("metric")) claim.checks.push_back(read_check(path, *table));
        if (const toml::node* checks = table->get("check")) {
          const auto* array = checks->as_array();
          if (!array)
            throw ScenarioError(line_of(path, *checks) + ": write checks as [[claim.check]]");
          for (const auto& c : *array) {
            const auto* check = c.as_table();
            if (!check) throw ScenarioError(line_of(path, c) + ": write checks as [[claim.check]]");
            claim.checks.push_back(read_check(path, *check));
          }
        }
        if (claim.checks.empty())
          throw ScenarioError(line_of(path, *table) + ": claim '" + claim.id +
                              "' has nothing to check (metric/rule or [[claim.check]])");
        file.claims.push_back(std::move(claim));
      }
    } else {
      throw ScenarioError(line_of(path, node) + ": unknown key '" + key +
                          "'; a claims file has experiments = [...], [captions] and [[claim]] "
                          "tables");
    }
  }
  for (const auto& [name, text] : file.captions) {
    if (std::find(file.experiments.begin(), file.experiments.end(), name) == file.experiments.end())
      throw ScenarioError(path + ": [captions] " + name +
                          ": not an experiment listed in experiments = [...]");
  }
  return file;
}

ClaimOutcome judge_claim(const Claim& claim, const MetricsLookup& metrics_of,
                         const SameTraceLookup& same_trace) {
  ClaimOutcome outcome;
  bool any_failed = false, any_partial = false, any_unjudged = false, any_unexercised = false;
  for (std::size_t c = 0; c < claim.checks.size(); ++c) {
    const auto& check = claim.checks[c];
    std::size_t held = 0, failed = 0;
    for (const auto& subject : check.subjects) {
      SubjectOutcome one{subject, c, std::nullopt, {}, true};
      one.holds = judge_subject(check, subject, metrics_of, one.evidence);
      if (compares(check.rule) && same_trace && same_trace(subject, check.baseline)) {
        // Whatever the figures say, they cannot come from the part the pair switches.
        one.holds = std::nullopt;
        one.exercised = false;
        any_unexercised = true;
        outcome.evidence.push_back(one.evidence + " (not exercised: " + subject + " and " +
                                   check.baseline + " ran identical traces)");
        one.evidence += "; not exercised: the two runs' traces are identical";
      } else if (!one.holds) {
        any_unjudged = true;
        outcome.evidence.push_back(one.evidence + " (not judged)");
      } else {
        (*one.holds ? held : failed) += 1;
        outcome.evidence.push_back(one.evidence + (*one.holds ? " (holds)" : " (fails)"));
      }
      outcome.subjects.push_back(std::move(one));
    }
    // A check made for several configurations is judged per configuration: one that fails
    // does not hide the others that hold.
    if (check.subjects.size() > 1) {
      outcome.configurations += check.subjects.size();
      outcome.configurations_holding += held;
    }
    if (failed > 0 && (held > 0 && check.subjects.size() > 1)) {
      any_partial = true;
    } else if (failed > 0) {
      any_failed = true;
    }
  }
  // An A/B pair that never exercised its part decides first: what the other checks say
  // about that configuration is not evidence about the part.
  outcome.verdict = any_unexercised ? Verdict::not_exercised
                    : any_failed    ? Verdict::does_not_reproduce
                    : any_partial   ? Verdict::partly_reproduces
                    : any_unjudged  ? Verdict::not_judged
                                    : Verdict::reproduces;
  return outcome;
}

}  // namespace servopneu::sim::report
