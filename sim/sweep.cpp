#include "sim/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <toml++/toml.h>

#include "sim/closed_loop.hpp"
#include "sim/move_feasibility.hpp"
#include "sim/output_files.hpp"
#include "sim/scenario_error.hpp"
#include "sim/scenario_keys.hpp"
#include "sim/scenario_table.hpp"
#include "sim/toml_file.hpp"

namespace servopneu::sim {

std::string number_text(double x) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
  std::string text(buffer, result.ptr);
  // Keep a float a float in TOML ("5" would read back as an integer).
  if (text.find_first_of(".en") == std::string::npos) text += ".0";
  return text;
}

namespace {

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", c);
      out += escape;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string line_of(const std::string& file, const toml::node& node) {
  return file + ":" + std::to_string(node.source().begin.line);
}

// The value as TOML text, so that it reaches load_scenario exactly as a --set would.
std::string value_text(const toml::node& node, const std::string& where) {
  if (const auto* i = node.as_integer()) return std::to_string(i->get());
  if (const auto* f = node.as_floating_point()) return number_text(f->get());
  if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
  if (const auto* s = node.as_string()) return quoted(s->get());
  if (const auto* a = node.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i)
      out += (i ? ", " : "") + value_text(*a->get(i), where);
    return out + "]";
  }
  throw ScenarioError(where + ": a grid value must be a number, string, boolean or array");
}

std::optional<double> number_of(const toml::node& node) {
  if (const auto* i = node.as_integer()) return static_cast<double>(i->get());
  if (const auto* f = node.as_floating_point()) return f->get();
  return std::nullopt;
}

[[noreturn]] void unknown_grid_key(const std::string& where, const std::string& key) {
  std::string message = where + ": [grid] unknown key '" + key + "'";
  auto hints = closest_scenario_keys(key);
  if (hints.empty() || key.find('.') == std::string::npos) hints.insert(hints.begin(), kStepKey);
  message += "; did you mean";
  for (std::size_t i = 0; i < hints.size(); ++i) message += (i ? ", " : " ") + hints[i];
  throw ScenarioError(message + " (servopneu keys lists the scenario keys)");
}

// [grid] "axis.payload_kg" = [...] and [grid.axis] payload_kg = [...] name the same key.
void collect_axes(const std::string& file, const toml::table& table, const std::string& prefix,
                  std::vector<std::pair<toml::source_position, GridAxis>>& out) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix + std::string(name.str());
    const std::string where = line_of(file, node);
    if (const auto* sub = node.as_table()) {
      collect_axes(file, *sub, key + ".", out);
      continue;
    }
    if (key != kStepKey && !find_scenario_key(key)) unknown_grid_key(where, key);
    const auto* values = node.as_array();
    if (!values || values->empty())
      throw ScenarioError(where + ": [grid] " + key +
                          " must be a non-empty array of the values to sweep");
    GridAxis axis{key, where, {}};
    for (const auto& value : *values) {
      if (key == kStepKey && !(number_of(value) && std::isfinite(*number_of(value))))
        throw ScenarioError(where + ": [grid] step_mm = " + value_text(value, where) +
                            ": every step must be a finite number of mm");
      axis.values.push_back(value_text(value, where));
    }
    out.emplace_back(node.source().begin, std::move(axis));
  }
}

const GridAxis* find_axis(const Grid& grid, const std::string& key) {
  for (const auto& axis : grid.axes)
    if (axis.key == key) return &axis;
  return nullptr;
}

double parse_number(const std::string& text) {
  toml::table parsed = toml::parse("v = " + text);
  return *number_of(*parsed.get("v"));
}

// A load_scenario message about an override starts "--set key=value: "; said of a grid
// value it names the grid file and line instead.
std::string as_grid_message(const std::string& message, const std::string& override_text,
                            const std::string& where, const std::string& section) {
  const std::string prefix = "--set " + override_text + ": ";
  if (message.starts_with(prefix))
    return where + ": " + section + " " + message.substr(prefix.size());
  return where + ": " + section + " " + override_text + ": " + message;
}

std::string law_override(const Grid& grid) {
  return "controller.law=" + quoted(grid.law);
}

std::vector<std::string> overrides_of(const Grid& grid, const std::vector<std::string>& values,
                                      double base_from_mm) {
  std::vector<std::string> overrides;
  if (!grid.law.empty()) overrides.push_back(law_override(grid));
  double from_mm = base_from_mm;
  for (std::size_t a = 0; a < grid.axes.size(); ++a)
    if (grid.axes[a].key == "demand.from_mm") from_mm = parse_number(values[a]);
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    if (grid.axes[a].key == kStepKey) {
      // Rounded to the nanometre, the unit's own position resolution, so that
      // 10 + 0.05 is written 10.05 and not 10.050000000000001.
      const double to_mm = std::round((from_mm + parse_number(values[a])) * 1e6) / 1e6;
      overrides.push_back("demand.to_mm=" + number_text(to_mm));
    } else {
      overrides.push_back(grid.axes[a].key + "=" + values[a]);
    }
  }
  return overrides;
}

std::string point_label(const Grid& grid, const std::vector<std::string>& values) {
  std::string label;
  for (std::size_t a = 0; a < grid.axes.size(); ++a)
    label += (a ? ", " : "") + grid.axes[a].key + " = " + display_value(values[a]);
  return label;
}

nlohmann::json percentiles_of(std::vector<double> samples) {
  std::erase_if(samples, [](double x) { return std::isnan(x); });
  nlohmann::json out;
  for (const auto& [name, p] :
       {std::pair{"p50", 50.0}, {"p90", 90.0}, {"p95", 95.0}, {"max", 100.0}}) {
    const auto value = percentile(samples, p);
    out[name] = value && std::isfinite(*value) ? nlohmann::json(*value) : nlohmann::json(nullptr);
  }
  out["samples"] = samples.size();
  return out;
}

double metric_or_nan(const nlohmann::json& metrics, const char* key) {
  if (!metrics.is_object() || !metrics.contains(key) || !metrics[key].is_number())
    return std::numeric_limits<double>::quiet_NaN();
  return metrics[key].get<double>();
}

}  // namespace

std::size_t Grid::size() const {
  std::size_t n = 1;
  for (const auto& axis : axes) n *= axis.values.size();
  return n;
}

Grid load_grid(const std::string& path) {
  const toml::table root = parse_toml_file(path, "grid");
  Grid grid;
  grid.file = path;
  std::string base;
  std::vector<std::pair<toml::source_position, GridAxis>> axes;
  for (const auto& [section, node] : root) {
    const std::string where = line_of(path, node);
    const auto* table = node.as_table();
    if (section.str() == "sweep" && table) {
      for (const auto& [name, value] : *table) {
        const std::string key(name.str());
        const auto* text = value.as_string();
        if ((key == "base" || key == "law" || key == "description") && !text)
          throw ScenarioError(line_of(path, value) + ": [sweep] " + key + " must be a string");
        if (key == "base") {
          base = text->get();
        } else if (key == "law") {
          grid.law = text->get();
        } else if (key != "description") {
          throw ScenarioError(line_of(path, value) + ": [sweep] unknown key '" + key +
                              "'; allowed: base, law, description");
        }
      }
    } else if (section.str() == "grid" && table) {
      collect_axes(path, *table, "", axes);
    } else {
      throw ScenarioError(where + ": unknown '" + std::string(section.str()) +
                          "'; a grid file has the sections [sweep] and [grid]");
    }
  }
  if (base.empty())
    throw ScenarioError(path + ": [sweep] base = \"scenario.toml\" is required (the scenario " +
                        "every point starts from, relative to the grid file)");
  const std::filesystem::path base_path(base);
  grid.base_path =
      (base_path.is_absolute() ? base_path : std::filesystem::path(path).parent_path() / base_path)
          .lexically_normal()
          .string();
  // toml++ keeps keys sorted; the grid's order is the order they were written in.
  std::stable_sort(axes.begin(), axes.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line
                                        : a.first.column < b.first.column;
  });
  for (auto& [position, axis] : axes) grid.axes.push_back(std::move(axis));
  if (find_axis(grid, kStepKey) && find_axis(grid, "demand.to_mm"))
    throw ScenarioError(find_axis(grid, kStepKey)->where +
                        ": [grid] step_mm and demand.to_mm both set the target; keep one");
  return grid;
}

std::vector<SweepPoint> expand_grid(const Grid& grid) {
  std::vector<std::string> base_overrides;
  if (!grid.law.empty()) base_overrides.push_back(law_override(grid));
  Scenario base;
  try {
    base = load_scenario(grid.base_path, base_overrides);
  } catch (const ScenarioError& e) {
    if (!grid.law.empty() && std::string(e.what()).starts_with("--set "))
      throw ScenarioError(as_grid_message(e.what(), base_overrides[0], grid.file, "[sweep] law:"));
    throw ScenarioError(grid.file + ": base scenario: " + e.what());
  }
  if (!base.closed_loop)
    throw ScenarioError(grid.file + ": base scenario " + grid.base_path +
                        " is open loop; a sweep judges positioning runs ([controller], [demand])");

  // Each value on its own first: a bad one is named with its line in the grid file.
  for (const auto& axis : grid.axes) {
    if (axis.key == kStepKey) continue;
    for (const auto& value : axis.values) {
      std::vector<std::string> overrides = base_overrides;
      overrides.push_back(axis.key + "=" + value);
      try {
        load_scenario(grid.base_path, overrides);
      } catch (const ScenarioError& e) {
        throw ScenarioError(as_grid_message(e.what(), overrides.back(), axis.where, "[grid]"));
      }
    }
  }

  // The base file is read and parsed once; every point applies its overrides to that table
  // (what load_scenario does per call, and what a Dask worker does per chunk).
  const toml::table base_root = parse_toml_file(grid.base_path, "scenario");
  const std::size_t count = grid.size();
  std::vector<SweepPoint> points(count);
  const double base_from_mm = base.demand.from_m * 1e3;
  run_in_parallel(count, default_jobs(), [&](std::size_t index) {
    SweepPoint& point = points[index];
    point.index = index;
    // Row-major: the last axis varies fastest.
    std::size_t rest = index;
    point.values.resize(grid.axes.size());
    for (std::size_t a = grid.axes.size(); a-- > 0;) {
      const auto& values = grid.axes[a].values;
      point.values[a] = values[rest % values.size()];
      rest /= values.size();
    }
    point.overrides = overrides_of(grid, point.values, base_from_mm);
    try {
      point.scenario = scenario_from_table(grid.base_path, base_root, point.overrides);
    } catch (const ScenarioError& e) {
      throw ScenarioError(grid.file + ": point " + std::to_string(index + 1) + " of " +
                          std::to_string(count) + " (" + point_label(grid, point.values) +
                          "): " + e.what());
    }
  });
  return points;
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

std::string csv_value(const nlohmann::json& value) {
  if (value.is_null()) return "";
  if (value.is_boolean()) return value.get<bool>() ? "true" : "false";
  if (value.is_number()) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value.get<double>());
    return std::string(buffer, result.ptr);
  }
  return csv_field(value.is_string() ? value.get<std::string>() : value.dump());
}

std::string display_value(const std::string& toml_text) {
  if (toml_text.size() < 2 || toml_text.front() != '"') return toml_text;
  toml::table parsed = toml::parse("v = " + toml_text);
  return std::string(parsed.get("v")->as_string()->get());
}

const std::vector<std::string>& metric_keys() {
  static const std::vector<std::string> keys = {
      "final_error_mm",        "final_error_counts",
      "overshoot_mm",          "rise_time_s",
      "settling_time_s",       "settled",
      "profile_end_s",         "settled_after_profile_s",
      "hold_start_s",          "hold_peak_to_peak_mm",
      "valve_reversals_per_s", "min_exhaust_pressure_bar",
      "air_consumption_nl",    "max_abs_u",
  };
  return keys;
}

std::string failure_reason(const nlohmann::json& metrics) {
  const double counts = metric_or_nan(metrics, "final_error_counts");
  const double overshoot = metric_or_nan(metrics, "overshoot_mm");
  if (std::isnan(counts) || std::isnan(overshoot) || !metrics.contains("settled"))
    return "no positioning metrics";
  std::string reason;
  auto add = [&reason](const std::string& part) { reason += (reason.empty() ? "" : "; ") + part; };
  auto shown = [](double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return std::string(buffer);
  };
  if (std::abs(counts) > 1) add("final error " + shown(counts) + " counts");
  if (!(overshoot < 0.5)) add("overshoot " + shown(overshoot) + " mm");
  if (!metrics["settled"].get<bool>()) add("not settled");
  return reason;
}

std::optional<double> percentile(std::vector<double> samples, double p) {
  if (samples.empty()) return std::nullopt;
  std::sort(samples.begin(), samples.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * static_cast<double>(samples.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(rank));
  const std::size_t above = std::min(below + 1, samples.size() - 1);
  const double fraction = rank - static_cast<double>(below);
  if (fraction == 0 || samples[below] == samples[above]) return samples[below];
  // An infinite neighbour makes the interpolated rank infinite too.
  return samples[below] + fraction * (samples[above] - samples[below]);
}

unsigned default_jobs() {
  return std::max(1u, std::thread::hardware_concurrency());
}

void run_in_parallel(std::size_t count, unsigned jobs, const std::function<void(std::size_t)>& task,
                     const Progress& progress) {
  if (jobs == 0) jobs = default_jobs();
  const auto threads =
      static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(count, 1)));
  std::atomic<std::size_t> next{0};
  // Once a task fails, later indices are skipped; earlier ones still run, so the error
  // rethrown is always that of the lowest failing index, whatever the scheduling.
  std::atomic<std::size_t> first_failed{count};
  std::mutex lock;
  std::exception_ptr error;
  std::size_t done = 0;
  auto worker = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= count) return;
      if (i > first_failed.load()) continue;
      try {
        task(i);
      } catch (...) {
        std::lock_guard guard(lock);
        if (i < first_failed.load()) {
          first_failed = i;
          error = std::current_exception();
        }
      }
      if (progress) {
        std::lock_guard guard(lock);
        progress(++done, count);
      }
    }
  };
  if (threads <= 1) {
    worker();
  } else {
    std::vector<std::jthread> pool;
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  }
  if (error) std::rethrow_exception(error);
}

SweepRun run_sweep_point(const Scenario& scenario) {
  SweepRun run;
  try {
    // A sweep judges closed-loop runs (expand_grid refuses an open-loop base): only the
    // metrics are computed, not the trace's other columns nor the summary.
    run.metrics = scenario.closed_loop
                      ? closed_loop_metrics(scenario)
                      : run_scenario(scenario).summary.value("metrics", nlohmann::json());
    run.failure = failure_reason(run.metrics);
  } catch (const std::exception& e) {
    run.run_error = true;
    run.failure = std::string("run failed: ") + e.what();
  }
  return run;
}

SweepResult run_sweep(const Grid& grid, std::vector<SweepPoint> points, unsigned jobs,
                      const Progress& progress) {
  SweepResult result;
  result.grid = grid;
  result.points = std::move(points);
  result.runs.resize(result.points.size());
  result.jobs = jobs == 0 ? default_jobs() : jobs;
  const auto start = std::chrono::steady_clock::now();
  run_in_parallel(
      result.points.size(), result.jobs,
      [&result](std::size_t i) { result.runs[i] = run_sweep_point(result.points[i].scenario); },
      progress);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

std::string sweep_csv(const SweepResult& result) {
  const auto& axes = result.grid.axes;
  const bool has_step = find_axis(result.grid, kStepKey) != nullptr;
  std::string out = "index";
  for (const auto& axis : axes) out += "," + csv_field(axis.key);
  if (has_step) out += ",demand.to_mm";
  for (const auto& key : metric_keys()) out += "," + key;
  out += ",pass,failure,feasible\n";
  for (std::size_t i = 0; i < result.points.size(); ++i) {
    const auto& point = result.points[i];
    const auto& run = result.runs[i];
    out += std::to_string(point.index);
    for (const auto& value : point.values) out += "," + csv_field(display_value(value));
    // In mm rounded to the nanometre, as the grid's step_mm computed it.
    if (has_step) out += "," + csv_value(std::round(point.scenario.demand.to_m * 1e9) / 1e6);
    for (const auto& key : metric_keys())
      out +=
          "," + (run.metrics.is_object() && run.metrics.contains(key) ? csv_value(run.metrics[key])
                                                                      : std::string());
    out += std::string(",") + (run.failure.empty() ? "true" : "false") + "," +
           csv_field(run.failure) + "," +
           (move_feasibility(point.scenario).feasible ? "true" : "false") + "\n";
  }
  return out;
}

nlohmann::json sweep_summary(const SweepResult& result) {
  const auto& grid = result.grid;
  const std::size_t n = result.points.size();
  std::size_t passed = 0, errors = 0, settled = 0, feasible = 0, passed_feasible = 0;
  std::vector<double> error_mm, error_counts, overshoot, settling, after_profile;
  nlohmann::json failing = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& run = result.runs[i];
    if (run.failure.empty()) ++passed;
    if (run.run_error) ++errors;
    const MoveFeasibility f = move_feasibility(result.points[i].scenario);
    if (f.feasible) {
      ++feasible;
      if (run.failure.empty()) ++passed_feasible;
    }
    if (run.failure.empty() == false) {
      nlohmann::json values;
      for (std::size_t a = 0; a < grid.axes.size(); ++a)
        values[grid.axes[a].key] = display_value(result.points[i].values[a]);
      nlohmann::json row = {
          {"index", result.points[i].index}, {"values", values}, {"failure", run.failure}};
      if (!f.feasible) row["infeasible"] = f.reason;
      failing.push_back(std::move(row));
    }
    if (run.run_error) continue;
    error_mm.push_back(std::abs(metric_or_nan(run.metrics, "final_error_mm")));
    error_counts.push_back(std::abs(metric_or_nan(run.metrics, "final_error_counts")));
    overshoot.push_back(metric_or_nan(run.metrics, "overshoot_mm"));
    const double t = metric_or_nan(run.metrics, "settling_time_s");
    if (std::isfinite(t)) ++settled;
    settling.push_back(std::isfinite(t) ? t : std::numeric_limits<double>::infinity());
    const double t_p = metric_or_nan(run.metrics, "settled_after_profile_s");
    after_profile.push_back(std::isfinite(t_p) ? t_p : std::numeric_limits<double>::infinity());
  }

  nlohmann::json by_key = nlohmann::json::array();
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& value : grid.axes[a].values) {
      std::size_t runs = 0, ok = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (result.points[i].values[a] != value) continue;
        ++runs;
        ok += result.runs[i].failure.empty() ? 1 : 0;
      }
      rows.push_back({{"value", display_value(value)},
                      {"runs", runs},
                      {"passed", ok},
                      {"pass_rate", runs ? static_cast<double>(ok) / runs : 0.0}});
    }
    by_key.push_back({{"key", grid.axes[a].key}, {"values", rows}});
  }

  nlohmann::json law = grid.law.empty() ? nlohmann::json(nullptr) : nlohmann::json(grid.law);
  if (law.is_null() && n > 0) {
    const auto parameters = scenario_to_json(result.points[0].scenario);
    if (parameters.contains("controller") && parameters["controller"].contains("law"))
      law = parameters["controller"]["law"];
  }
  nlohmann::json out;
  out["grid"] = grid.file;
  out["base"] = grid.base_path;
  out["law"] = law;
  out["runs"] = n;
  out["passed"] = passed;
  out["pass_rate"] = n ? static_cast<double>(passed) / static_cast<double>(n) : 0.0;
  out["pass_criterion"] = kPassCriterion;
  // The points any controller can make (sim/move_feasibility.hpp) and how many of them pass.
  out["feasible_runs"] = feasible;
  out["passed_feasible"] = passed_feasible;
  out["pass_rate_feasible"] =
      feasible ? static_cast<double>(passed_feasible) / static_cast<double>(feasible) : 0.0;
  out["run_errors"] = errors;
  out["settled_runs"] = settled;
  out["percentiles"] = {
      {"abs_final_error_mm", percentiles_of(error_mm)},
      {"abs_final_error_counts", percentiles_of(error_counts)},
      {"overshoot_mm", percentiles_of(overshoot)},
      {"settling_time_s", percentiles_of(settling)},
      {"settled_after_profile_s", percentiles_of(after_profile)},
  };
  out["percentile_note"] =
      "over the runs that completed; a run that never settled counts as an infinite settling "
      "time, so a null settling percentile means more runs than that did not settle";
  out["by_key"] = by_key;
  out["failing"] = failing;
  out["wall_s"] = result.wall_s;
  out["jobs"] = result.jobs;
  out["runs_per_s"] = result.wall_s > 0 ? static_cast<double>(n) / result.wall_s : 0.0;
  return out;
}

void write_sweep(const std::string& dir, const SweepResult& result) {
  ensure_output_dir(dir);
  write_file_atomically(dir + "/runs.csv", sweep_csv(result));
  write_file_atomically(dir + "/summary.json", sweep_summary(result).dump(2) + "\n");
}

Progress stderr_progress(std::string label) {
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  const auto start = std::chrono::steady_clock::now();
  auto last_decile = std::make_shared<std::size_t>(0);
  auto last_drawn_s = std::make_shared<double>(-1.0);
  return [terminal, start, last_decile, last_drawn_s, label = std::move(label)](std::size_t done,
                                                                                std::size_t total) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
    if (terminal) {
      // Ten redraws a second are enough to watch; thousands would cost terminal time.
      if (done != total && elapsed - *last_drawn_s < 0.1) return;
      *last_drawn_s = elapsed;
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(kWidth * done / std::max<std::size_t>(total, 1));
      const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
      std::fprintf(stderr, "\r%s [%s%s] %zu/%zu  %.1f runs/s  %.0f s left ", label.c_str(),
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(kWidth - filled), '.').c_str(), done, total,
                   rate, eta);
      if (done == total) std::fputc('\n', stderr);
    } else {
      const std::size_t decile = 10 * done / std::max<std::size_t>(total, 1);
      if (decile == *last_decile) return;
      *last_decile = decile;
      std::fprintf(stderr, "%s: %zu/%zu runs done (%.1f runs/s)\n", label.c_str(), done, total,
                   rate);
    }
    std::fflush(stderr);
  };
}

}  // namespace servopneu::sim
