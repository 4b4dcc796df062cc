#include "io/web/operating_window_server.hpp"

#include <httplib.h>
#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <vector>

#include "firmware/commissioning/commissioning.hpp"
#include "firmware/control/law_bank.hpp"
#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/supervision/error_code.hpp"
#include "io/web/parameter_backup.hpp"
#include "io/web/request_guard.hpp"
#include "io/web/sample_format.hpp"
#include "io/web/sample_history.hpp"
#include "io/web/snapshot_ring.hpp"
#include "io/web/step_metrics.hpp"
#include "io/web/unit_link.hpp"

namespace servopneu::io::web {
namespace {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

void reply_json(httplib::Response& res, const json& body, int status = 200) {
  res.status = status;
  // Messages echo what the client sent (a Host, a parameter name): bytes that are not
  // UTF-8 become U+FFFD instead of an exception (found by tests/fuzz/http_api_fuzz.cpp).
  res.set_content(body.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
}

// Figures a page reports back about itself (tick-to-pixel latency, frames, drops).
struct PageFigures {
  std::vector<double> latency_ms;  // the latest reports, bounded
  std::uint64_t frames = 0;
  std::uint64_t stream_drops = 0;  // samples the server could not deliver to this page
  bool open = false;
};

json percentiles(std::vector<double> v) {
  if (v.empty()) return json::object();
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, std::size_t(q * (v.size() - 1)))]; };
  return {{"n", v.size()}, {"p50", at(0.5)}, {"p95", at(0.95)}, {"max", v.back()}};
}

// A query parameter as a number in [lo, hi] (an integer when `integer`); absent leaves
// `value` as it is. Otherwise replies 400 naming the parameter and the range.
bool query_number(const httplib::Request& req, const char* name, double lo, double hi, bool integer,
                  double& value, httplib::Response& res) {
  if (!req.has_param(name)) return true;
  const std::string text = req.get_param_value(name);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  const bool parsed = !text.empty() && end == text.c_str() + text.size();
  if (parsed && std::isfinite(v) && v >= lo && v <= hi && (!integer || std::trunc(v) == v)) {
    value = v;
    return true;
  }
  char range[96];
  std::snprintf(range, sizeof range, "%s in [%.15g, %.15g]", integer ? "an integer" : "a number",
                lo, hi);
  reply_json(res,
             {{"ok", false},
              {"message", std::string("query parameter '") + name + "' = '" + text +
                              "' refused: allowed is " + range}},
             400);
  return false;
}

constexpr std::size_t kRingSize = 4096;    // 8 s of 2 ms ticks between collector runs
constexpr double kTicksPerSecond = 500.0;  // the unit's 2 ms tick
// The largest body any route needs: a parameter restore names every row (about 1400
// with the 64 position records, some 90 kB); larger ones are refused (413) without
// being buffered.
constexpr std::size_t kMaxBodyBytes = 1024 * 1024;
// Each open stream holds one of the pool's threads for as long as it is open. Capping the
// streams keeps the rest of the pool for commands and state, whatever the streams do.
constexpr int kMaxStreams = 8;
constexpr std::size_t kPoolThreads = 32;
// Figures of closed pages kept for /api/stats (a page reconnects with a new id).
constexpr std::size_t kKeepClosedPages = 64;

}  // namespace

struct OperatingWindowServer::Impl {
  Impl(modbus::UnitGateway<float>& g, WebOptions o)
      : gateway(g), options(std::move(o)), link(g), history(options.history_samples) {}

  modbus::UnitGateway<float>& gateway;
  WebOptions options;
  UnitLink link;
  SampleHistory history;
  std::unique_ptr<SpscRing<Sample, kRingSize>> ring =
      std::make_unique<SpscRing<Sample, kRingSize>>();
  httplib::Server http;
  std::thread listener;
  std::thread collector;
  std::atomic<bool> running{false};
  std::uint16_t bound_port = 0;

  std::mutex pages_mutex;
  std::map<std::uint64_t, PageFigures> pages;  // ids issued by stream() only: bounded
  std::uint64_t next_page = 1;
  std::atomic<int> open_streams{0};

  using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
  struct Route {
    std::string method;
    std::string path;
    Handler handler;
  };
  std::vector<Route> api;  // what the network and handle() dispatch to

  std::uint16_t served_port() const { return bound_port != 0 ? bound_port : options.port; }
  // Host, Origin and Content-Type, before any body is read; true when refused (replied).
  bool refused(const httplib::Request& req, httplib::Response& res) const {
    const std::string host = req.get_header_value("Host");
    const std::string origin = req.get_header_value("Origin");
    const std::string type = req.get_header_value("Content-Type");
    const auto refusal =
        refuse_request({req.method, host, origin, type, req.local_addr}, served_port());
    if (!refusal) return false;
    res.set_header("Connection", "close");
    reply_json(res, {{"ok", false}, {"message", refusal->message}}, refusal->status);
    return true;
  }
  void forget_closed_pages() {  // pages_mutex held
    std::size_t closed = 0;
    for (const auto& [id, p] : pages) closed += p.open ? 0 : 1;
    for (auto it = pages.begin(); closed > kKeepClosedPages && it != pages.end();) {
      if (it->second.open) {
        ++it;
      } else {
        it = pages.erase(it);
        --closed;
      }
    }
  }

  void collect() {
    pthread_setname_np(pthread_self(), "web-collect");
    std::vector<Sample> batch;
    batch.reserve(kRingSize);
    while (running.load()) {
      Sample s;
      while (ring->pop(s)) batch.push_back(s);
      history.append(batch.data(), batch.size());
      batch.clear();
      // Far more often than the ring could fill; cheap when idle.
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

  void routes();
  void stream(const httplib::Request& req, httplib::Response& res);
  void command(const httplib::Request& req, httplib::Response& res);
  void state(httplib::Response& res);
  void parameters_get(httplib::Response& res);
  void faults(httplib::Response& res);
  void parameters_post(const httplib::Request& req, httplib::Response& res);
  void backup(httplib::Response& res);
  void restore(const httplib::Request& req, httplib::Response& res);
  void plc_get(httplib::Response& res);
  void plc_post(const httplib::Request& req, httplib::Response& res);
  void step_metrics(const httplib::Request& req, httplib::Response& res);
  void commissioning(httplib::Response& res);
  void record(const httplib::Request& req, httplib::Response& res);
  void stats(httplib::Response& res);
  void latency(const httplib::Request& req, httplib::Response& res);
};

void OperatingWindowServer::Impl::stream(const httplib::Request& req, httplib::Response& res) {
  // ?backlog=N: start N samples back (a page that reconnects fills its plot at once).
  double backlog = 0;
  if (!query_number(req, "backlog", 0, static_cast<double>(options.history_samples), true, backlog,
                    res)) {
    return;
  }
  if (open_streams.fetch_add(1) >= kMaxStreams) {
    open_streams.fetch_sub(1);
    res.set_header("Connection", "close");
    reply_json(res,
               {{"ok", false},
                {"message", "too many open streams (at most " + std::to_string(kMaxStreams) +
                                "): close another operating window first"}},
               503);
    return;
  }
  std::uint64_t page = 0;
  {
    std::lock_guard lock(pages_mutex);
    page = next_page++;
    pages[page].open = true;
  }
  std::uint64_t start = history.next_seq();
  const auto back = static_cast<std::uint64_t>(backlog);
  start = start > back ? start - back : 0;
  struct Cursor {
    std::uint64_t next = 0;
    std::uint64_t drops = 0;
    bool hello_sent = false;
    Clock::time_point deadline = Clock::now();
    std::vector<Sample> samples;
    std::string text;
  };
  auto cursor = std::make_shared<Cursor>();
  cursor->next = start;
  const auto period = std::chrono::microseconds(1'000'000 / std::max(1u, options.batch_rate_hz));
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, cursor, page, period](std::size_t, httplib::DataSink& sink) {
        Cursor& c = *cursor;
        if (!c.hello_sent) {
          c.hello_sent = true;
          const json hello = {
              {"page", page},
              {"columns", json::parse(sample_columns_json())},
              {"batch_rate_hz", options.batch_rate_hz},
              {"laws", [] {
                 json names = json::array();
                 for (std::size_t k = 0; k < fw::control::kLawKindCount; ++k)
                   names.push_back(fw::control::law_name(static_cast<fw::control::LawKind>(k)));
                 return names;
               }()}};
          const std::string text = "event: hello\ndata: " + hello.dump() + "\n\n";
          return sink.write(text.data(), text.size());
        }
        c.deadline += period;
        std::this_thread::sleep_until(c.deadline);
        if (Clock::now() - c.deadline > 10 * period) c.deadline = Clock::now();  // resync
        if (history.closed() || !running.load()) {
          sink.done();
          return false;
        }
        c.samples.clear();
        std::uint64_t skipped = 0;
        c.next = history.read_from(c.next, kRingSize, c.samples, skipped);
        c.drops += skipped;
        if (c.samples.empty()) return true;
        c.text.clear();
        c.text += "data: {\"seq\":";
        c.text += std::to_string(c.next);
        c.text += ",\"drops\":";
        c.text += std::to_string(c.drops);
        c.text += ",\"pub_ns\":";
        c.text += std::to_string(c.samples.back().publish_ns);
        c.text += ",\"rows\":[";
        for (std::size_t i = 0; i < c.samples.size(); ++i) {
          if (i) c.text += ',';
          append_sample_json(c.samples[i], c.text);
        }
        c.text += "]}\n\n";
        if (skipped) {
          std::lock_guard lock(pages_mutex);
          pages[page].stream_drops = c.drops;
        }
        return sink.write(c.text.data(), c.text.size());
      },
      [this, page](bool) {
        open_streams.fetch_sub(1);
        std::lock_guard lock(pages_mutex);
        if (auto it = pages.find(page); it != pages.end()) it->second.open = false;
        forget_closed_pages();
      });
}

void OperatingWindowServer::Impl::state(httplib::Response& res) {
  modbus::UnitGateway<float>::Snapshot s;
  if (!gateway.latest_snapshot(s)) {
    reply_json(res, {{"error", "the control tick has not run yet"}}, 503);
    return;
  }
  // The published snapshot carries what input registers 0-13 and 100-117 encode; reading
  // it, not the registers, keeps a watching page from feeding a PLC's watchdog.
  json bits = json::object();
  const std::pair<const char*, std::uint16_t> names[] = {
      {"ready_to_switch_on", fw::unit::sw::ready_to_switch_on},
      {"switched_on", fw::unit::sw::switched_on},
      {"operation_enabled", fw::unit::sw::operation_enabled},
      {"fault", fw::unit::sw::fault},
      {"voltage_enabled", fw::unit::sw::voltage_enabled},
      {"quick_stop_n", fw::unit::sw::quick_stop_n},
      {"switch_on_disabled", fw::unit::sw::switch_on_disabled},
      {"warning", fw::unit::sw::warning},
      {"remote", fw::unit::sw::remote},
      {"target_reached", fw::unit::sw::target_reached},
      {"internal_limit_active", fw::unit::sw::internal_limit_active},
      {"set_point_acknowledge", fw::unit::sw::set_point_acknowledge},
      {"following_error", fw::unit::sw::following_error}};
  for (const auto& [name, mask] : names) bits[name] = (s.statusword & mask) != 0;
  const auto& t = s.timing;
  reply_json(res, {{"cycle", s.cycle},
                   {"time_us", s.time_us},
                   {"state", drive_state_name(s.state)},
                   {"statusword", s.statusword},
                   {"bits", bits},
                   {"error_code", static_cast<unsigned>(s.error_code)},
                   {"error_text", error_code_text(s.error_code)},
                   {"position_nm", s.position_nm},
                   {"target_nm", s.target_nm},
                   {"following_error_nm", s.following_error_nm},
                   {"timing",
                    {{"last_period_us", t.last_period_us},
                     {"min_period_us", t.min_period_us},
                     {"max_period_us", t.max_period_us},
                     {"max_abs_jitter_us", t.max_abs_jitter_us},
                     {"missed_deadlines", t.missed_deadlines},
                     {"last_exec_us", t.last_exec_us},
                     {"max_exec_us", t.max_exec_us}}}});
}

void OperatingWindowServer::Impl::command(const httplib::Request& req, httplib::Response& res) {
  const json body = json::parse(req.body, nullptr, false);
  if (!body.is_object() || !body.contains("command") || !body["command"].is_string()) {
    reply_json(res, {{"ok", false}, {"message", "expected {\"command\": ...}"}}, 400);
    return;
  }
  const std::string name = body["command"];
  const double mm = 1e-3;
  auto number = [&](const char* key, double fallback) {
    return body.contains(key) && body[key].is_number() ? body[key].get<double>() : fallback;
  };
  const double velocity_m_s = number("velocity_mm_s", 0) * mm;
  const std::uint64_t seq = history.next_seq();
  CommandResult r;
  if (name == "enable") {
    r = link.enable();
  } else if (name == "disable") {
    r = link.disable();
  } else if (name == "fault_reset") {
    r = link.fault_reset();
  } else if (name == "go_to") {
    r = link.go_to(number("position_mm", NAN) * mm, false, velocity_m_s);
  } else if (name == "move" || name == "step") {
    // A step test is a relative move; the page records the response from `seq` on.
    r = link.go_to(number("distance_mm", NAN) * mm, true, velocity_m_s);
  } else if (name == "jog_start") {
    r = link.jog_start(number("direction", 1) >= 0 ? 1 : -1, velocity_m_s);
  } else if (name == "jog_stop") {
    r = link.jog_stop();
  } else if (name == "halt") {
    r = link.halt(true);
  } else if (name == "resume") {
    r = link.halt(false);
  } else if (name == "save") {
    r = link.save_parameters();
  } else if (name == "commission") {
    r = link.commission();
  } else if (name == "home") {
    r = link.home();
  } else if (name == "start_record") {
    const double record = number("record", NAN);
    r = std::isfinite(record) && record == std::floor(record)
            ? link.start_record(static_cast<int>(record))
            : CommandResult{false, "start_record: \"record\" must be a whole number 1-64"};
  } else if (name == "press") {
    r = link.press(number("position_mm", NAN) * mm);
  } else {
    r = {false, "unknown command '" + name + "'"};
  }
  reply_json(res, {{"ok", r.ok}, {"message", r.message}, {"seq", seq}}, r.ok ? 200 : 409);
}

// The unit's fault history (input fault_history block) with each code's text.
void OperatingWindowServer::Impl::faults(httplib::Response& res) {
  std::vector<FaultEntry> entries;
  std::uint32_t count = 0;
  std::string error;
  if (!link.read_fault_history(entries, count, &error)) {
    reply_json(res, {{"error", error}}, 503);
    return;
  }
  json out = json::array();
  for (const FaultEntry& e : entries) {
    out.push_back({{"code", e.code},
                   {"text", error_code_text(static_cast<fw::unit::ErrorCode>(e.code))},
                   {"cycle", e.cycle},
                   {"time_ms", e.time_ms}});
  }
  reply_json(res, {{"count", count}, {"faults", out}});
}

void OperatingWindowServer::Impl::parameters_get(httplib::Response& res) {
  std::vector<ParameterValue> rows;
  std::string error;
  if (!link.read_parameters(rows, &error)) {
    reply_json(res, {{"error", error}}, 503);
    return;
  }
  json out = json::array();
  for (const ParameterValue& p : rows) {
    const auto& d = *p.descriptor;
    out.push_back({{"row", p.row},
                   {"address", p.address},
                   {"name", d.name},
                   {"unit", d.unit},
                   {"type", d.type == fw::unit::ParamType::i32 ? "i32" : "f32"},
                   {"min", d.min},
                   {"max", d.max},
                   {"doc", d.doc},
                   {"value", p.value}});
  }
  json laws = json::array();
  for (std::size_t k = 0; k < fw::control::kLawKindCount; ++k) {
    laws.push_back(fw::control::law_name(static_cast<fw::control::LawKind>(k)));
  }
  reply_json(res, {{"parameters", out}, {"laws", laws}});
}

namespace {
// A body {"name": value, ...} as pairs; otherwise replies 400 naming the bad entry.
bool name_values(const httplib::Request& req, std::vector<std::pair<std::string, double>>& values,
                 httplib::Response& res) {
  const json body = json::parse(req.body, nullptr, false);
  if (!body.is_object() || body.empty()) {
    reply_json(res, {{"ok", false}, {"message", "expected {\"name\": value, ...}"}}, 400);
    return false;
  }
  for (const auto& [name, value] : body.items()) {
    if (!value.is_number()) {
      reply_json(res, {{"ok", false}, {"message", "'" + name + "': not a number"}}, 400);
      return false;
    }
    values.emplace_back(name, value.get<double>());
  }
  return true;
}
}  // namespace

void OperatingWindowServer::Impl::parameters_post(const httplib::Request& req,
                                                  httplib::Response& res) {
  std::vector<std::pair<std::string, double>> values;
  if (!name_values(req, values, res)) return;
  const CommandResult r = link.write_parameters(values);
  reply_json(res, {{"ok", r.ok}, {"message", r.message}}, r.ok ? 200 : 409);
}

// The parameter set as a file (parameter_backup.hpp).
void OperatingWindowServer::Impl::backup(httplib::Response& res) {
  std::vector<ParameterValue> rows;
  std::string error;
  if (!link.read_parameters(rows, &error)) {
    reply_json(res, {{"ok", false}, {"message", error}}, 503);
    return;
  }
  res.set_header("Content-Disposition", "attachment; filename=\"servopneu-parameters.json\"");
  res.set_content(backup_text(rows), "application/json");
}

void OperatingWindowServer::Impl::restore(const httplib::Request& req, httplib::Response& res) {
  const RestoreSet set = parse_backup(req.body);
  if (!set.problems.empty()) {
    std::string text;
    for (const std::string& p : set.problems) text += (text.empty() ? "" : "; ") + p;
    reply_json(res, {{"ok", false}, {"message", "restore refused: " + text + "; nothing written"}},
               400);
    return;
  }
  CommandResult r = link.write_parameters(set.values);
  r.message = (r.ok ? "restored " + std::to_string(set.values.size()) + " objects: "
                    : std::string("restore refused: ")) +
              r.message;
  reply_json(res, {{"ok", r.ok}, {"message", r.message}}, r.ok ? 200 : 409);
}

// The PLC objects (kPlcObjects) with their values; `settable` ones the page writes.
void OperatingWindowServer::Impl::plc_get(httplib::Response& res) {
  std::vector<PlcObjectValue> rows;
  std::string error;
  if (!link.read_plc_table(rows, &error)) {
    reply_json(res, {{"error", error}}, 503);
    return;
  }
  json out = json::array();
  for (const PlcObjectValue& p : rows) {
    const auto& o = p.row->object;
    out.push_back({{"name", o.name},
                   {"address", o.address},
                   {"type", fw::dictionary::type_name(o.type)},
                   {"unit", o.unit},
                   {"min", o.min},
                   {"max", o.max},
                   {"default", o.default_value},
                   {"doc", o.doc},
                   {"settable", p.settable},
                   {"value", p.value}});
  }
  reply_json(res, {{"objects", out}});
}

void OperatingWindowServer::Impl::plc_post(const httplib::Request& req, httplib::Response& res) {
  std::vector<std::pair<std::string, double>> values;
  if (!name_values(req, values, res)) return;
  const CommandResult r = link.write_plc_settings(values);
  reply_json(res, {{"ok", r.ok}, {"message", r.message}}, r.ok ? 200 : 409);
}

// A step test's figures from the unit's samples since the command's `seq`
// (?from=SEQ[&seconds=N]), as docs/metrics.md defines them (sim/metrics).
void OperatingWindowServer::Impl::step_metrics(const httplib::Request& req,
                                               httplib::Response& res) {
  double from_seq = -1;
  double seconds = static_cast<double>(options.history_samples) / kTicksPerSecond;
  if (!query_number(req, "from", 0, 9007199254740992.0, true, from_seq, res) ||
      !query_number(req, "seconds", 0, seconds, false, seconds, res)) {
    return;
  }
  if (from_seq < 0) {
    reply_json(
        res, {{"ok", false}, {"message", "query parameter 'from' (a command's seq) missing"}}, 400);
    return;
  }
  std::vector<Sample> samples;
  std::uint64_t skipped = 0;
  history.read_from(static_cast<std::uint64_t>(from_seq),
                    static_cast<std::size_t>(seconds * kTicksPerSecond), samples, skipped);
  std::vector<ParameterValue> rows;
  std::string error;
  if (!link.read_parameters(rows, &error)) {
    reply_json(res, {{"ok", false}, {"message", error}}, 503);
    return;
  }
  const auto* sensor = fw::unit::parameter_named("sensor_kind");
  const auto row = static_cast<std::size_t>(sensor - fw::unit::kParameterTable<float>.data());
  const auto kind = static_cast<fw::PositionSensorKind>(static_cast<int>(rows.at(row).value));
  const std::optional<StepMetrics> step = measure_step(samples, kind);
  if (!step) {
    reply_json(res, {{"ok", false},
                     {"samples", samples.size()},
                     {"message", "no move of one count or more in the samples since seq " +
                                     std::to_string(static_cast<std::uint64_t>(from_seq))}});
    return;
  }
  const sim::PositioningMetrics& m = step->metrics;
  const double distance_m = step->target_m - step->from_m;
  const auto or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  reply_json(res, {{"ok", true},
                   {"samples", step->samples},
                   {"skipped", skipped},
                   {"from_mm", step->from_m * 1e3},
                   {"target_mm", step->target_m * 1e3},
                   {"distance_mm", distance_m * 1e3},
                   {"count_um", step->resolution_m * 1e6},
                   {"band_um", step->band_m * 1e6},
                   {"rise_s", or_null(m.rise_time_s)},
                   {"overshoot_um", m.overshoot_mm * 1e3},
                   {"overshoot_pct", m.overshoot_mm * 1e-3 / std::abs(distance_m) * 100},
                   {"settling_s", m.settled ? json(m.settling_time_s) : json(nullptr)},
                   {"settled", m.settled},
                   {"final_error_counts", m.final_error_counts},
                   {"final_error_um", m.final_error_mm * 1e3},
                   {"hold_peak_to_peak_um", m.hold_peak_to_peak_mm * 1e3},
                   {"valve_reversals_per_s", m.valve_reversals_per_s},
                   {"max_abs_u", m.max_abs_u}});
}

// The commissioning routine's report and the axis model (UnitLink::read_commissioning),
// with the movement test's verdict and the error's text.
void OperatingWindowServer::Impl::commissioning(httplib::Response& res) {
  CommissioningView view;
  std::string error;
  if (!link.read_commissioning(view, &error)) {
    reply_json(res, {{"error", error}}, 503);
    return;
  }
  json report = json::array();
  json out = {{"available", !view.report.empty()}};
  for (const auto& [o, value] : view.report) {
    report.push_back({{"name", o.name},
                      {"address", o.address},
                      {"type", fw::dictionary::type_name(o.type)},
                      {"unit", o.unit},
                      {"doc", o.doc},
                      {"value", value}});
    // The routine's status objects by their dictionary names, without the prefix.
    const std::string name = o.name;
    for (const char* key : {"state", "phase", "progress", "error"}) {
      if (name == std::string("commissioning.") + key) out[key] = value;
    }
  }
  json model = json::array();
  for (const ParameterValue& p : view.model) {
    const auto& d = *p.descriptor;
    model.push_back({{"name", d.name},
                     {"address", p.address},
                     {"unit", d.unit},
                     {"type", fw::dictionary::type_name(d.type)},
                     {"min", d.min},
                     {"max", d.max},
                     {"doc", d.doc},
                     {"value", p.value}});
  }
  out["report"] = report;
  out["model"] = model;
  if (out.contains("error")) {
    using fw::commissioning::CommissioningError;
    const auto code = static_cast<CommissioningError>(static_cast<int>(out["error"].get<double>()));
    out["error_text"] = fw::commissioning::error_text(code);
    // The movement test's verdicts are the installation faults (error_code.hpp); it has
    // passed once the routine is past its phases (Commissioning::Phase).
    using Phase = fw::commissioning::Commissioning<float>::Phase;
    const bool fault = fw::unit::installation_fault_code(code) != fw::unit::ErrorCode::none;
    const double phase = out.value("phase", 0.0);
    const bool beyond = phase > static_cast<int>(Phase::movement_settle);
    out["movement_test"] = fault                              ? "failed"
                           : beyond                           ? "passed"
                           : code != CommissioningError::none ? "not finished"
                                                              : "pending";
    if (fault) out["movement_test_error"] = fw::commissioning::error_text(code);
    out["state_name"] = [&] {
      using fw::commissioning::CommissioningStatus;
      switch (static_cast<CommissioningStatus>(static_cast<int>(out.value("state", 0.0)))) {
        case CommissioningStatus::idle:
          return "idle";
        case CommissioningStatus::running:
          return "running";
        case CommissioningStatus::done:
          return "done";
        case CommissioningStatus::error:
          return "error";
      }
      return "?";
    }();
  }
  reply_json(res, out);
}

void OperatingWindowServer::Impl::record(const httplib::Request& req, httplib::Response& res) {
  // ?seconds=N: the last N s; ?from=SEQ: every sample since a command's `seq`.
  const std::uint64_t newest = history.next_seq();
  const double history_s = static_cast<double>(options.history_samples) / kTicksPerSecond;
  double seconds = std::min(10.0, history_s);
  double from_seq = -1;
  if (!query_number(req, "from", 0, 9007199254740992.0, true, from_seq, res) ||
      !query_number(req, "seconds", 0, history_s, false, seconds, res)) {
    return;
  }
  std::uint64_t from = 0;
  if (from_seq >= 0) {
    from = static_cast<std::uint64_t>(from_seq);
  } else {
    const auto count = static_cast<std::uint64_t>(seconds * kTicksPerSecond);
    from = newest > count ? newest - count : 0;
  }
  std::vector<Sample> samples;
  std::uint64_t skipped = 0;
  history.read_from(from, options.history_samples, samples, skipped);
  std::string csv = sample_csv_header();
  csv.reserve(samples.size() * 160);
  for (const Sample& s : samples) append_sample_csv(s, csv);
  res.set_header("Content-Disposition", "attachment; filename=\"servopneu-record.csv\"");
  res.set_content(csv, "text/csv");
}

void OperatingWindowServer::Impl::stats(httplib::Response& res) {
  json pages_json = json::object();
  {
    std::lock_guard lock(pages_mutex);
    for (const auto& [id, p] : pages) {
      pages_json[std::to_string(id)] = {{"open", p.open},
                                        {"frames", p.frames},
                                        {"stream_drops", p.stream_drops},
                                        {"latency_ms", percentiles(p.latency_ms)}};
    }
  }
  reply_json(
      res,
      {{"samples", history.next_seq()}, {"publish_drops", ring->dropped()}, {"pages", pages_json}});
}

void OperatingWindowServer::Impl::latency(const httplib::Request& req, httplib::Response& res) {
  const json body = json::parse(req.body, nullptr, false);
  if (!body.is_object() || !body.contains("page") || !body["page"].is_number_unsigned() ||
      !body.contains("latency_ms") || !body["latency_ms"].is_array() ||
      (body.contains("frames") && !body["frames"].is_number_unsigned())) {
    reply_json(res,
               {{"ok", false},
                {"message", "expected {\"page\": id, \"latency_ms\": [...], \"frames\": count}"}},
               400);
    return;
  }
  std::lock_guard lock(pages_mutex);
  // Only pages this server opened report figures: a made-up id would grow the map.
  const auto it = pages.find(body["page"].get<std::uint64_t>());
  if (it == pages.end()) {
    reply_json(res, {{"ok", false}, {"message", "unknown page id (ids come from /api/stream)"}},
               404);
    return;
  }
  PageFigures& p = it->second;
  for (const auto& v : body["latency_ms"]) {
    if (v.is_number()) p.latency_ms.push_back(v.get<double>());
  }
  constexpr std::size_t kKeep = 5000;
  if (p.latency_ms.size() > kKeep) {
    p.latency_ms.erase(p.latency_ms.begin(), p.latency_ms.end() - kKeep);
  }
  if (body.contains("frames")) p.frames = body["frames"].get<std::uint64_t>();
  reply_json(res, {{"ok", true}});
}

void OperatingWindowServer::Impl::routes() {
  http.new_task_queue = [] { return new httplib::ThreadPool(kPoolThreads); };
  http.set_payload_max_length(kMaxBodyBytes);
  // Every request, the page's files included, passes the guard before its body is read.
  http.set_pre_routing_handler([this](const httplib::Request& q, httplib::Response& r) {
    return refused(q, r) ? httplib::Server::HandlerResponse::Handled
                         : httplib::Server::HandlerResponse::Unhandled;
  });
  api = {
      {"GET", "/api/stream", [this](const auto& q, auto& r) { stream(q, r); }},
      {"GET", "/api/state", [this](const auto&, auto& r) { state(r); }},
      {"GET", "/api/faults", [this](const auto&, auto& r) { faults(r); }},
      {"GET", "/api/clock",
       [](const auto&, auto& r) {
         reply_json(r, {{"now_ns", now_ns()}});
       }},
      {"POST", "/api/command", [this](const auto& q, auto& r) { command(q, r); }},
      {"GET", "/api/parameters", [this](const auto&, auto& r) { parameters_get(r); }},
      {"POST", "/api/parameters", [this](const auto& q, auto& r) { parameters_post(q, r); }},
      {"GET", "/api/parameters/backup", [this](const auto&, auto& r) { backup(r); }},
      {"POST", "/api/parameters/restore", [this](const auto& q, auto& r) { restore(q, r); }},
      {"GET", "/api/plc_objects", [this](const auto&, auto& r) { plc_get(r); }},
      {"POST", "/api/plc_objects", [this](const auto& q, auto& r) { plc_post(q, r); }},
      {"GET", "/api/step", [this](const auto& q, auto& r) { step_metrics(q, r); }},
      {"GET", "/api/commissioning", [this](const auto&, auto& r) { commissioning(r); }},
      {"GET", "/api/record", [this](const auto& q, auto& r) { record(q, r); }},
      {"GET", "/api/stats", [this](const auto&, auto& r) { stats(r); }},
      {"POST", "/api/latency", [this](const auto& q, auto& r) { latency(q, r); }},
      {"GET", "/api/info",
       [this](const auto&, auto& r) {
         reply_json(r, {{"report", !options.report_dir.empty()}});
       }},
  };
  for (const Route& route : api) {
    if (route.method == "GET") {
      http.Get(route.path, route.handler);
    } else {
      http.Post(route.path, route.handler);
    }
  }
  http.set_exception_handler(
      [](const httplib::Request&, httplib::Response& r, std::exception_ptr e) {
        std::string what = "internal error";
        try {
          if (e) std::rethrow_exception(e);
        } catch (const std::exception& ex) {
          what = ex.what();
        } catch (...) {
        }
        reply_json(r, {{"ok", false}, {"message", what}}, 400);
      });
}

OperatingWindowServer::OperatingWindowServer(modbus::UnitGateway<float>& gateway,
                                             WebOptions options)
    : impl_(std::make_unique<Impl>(gateway, std::move(options))) {}

OperatingWindowServer::~OperatingWindowServer() {
  stop();
}

bool OperatingWindowServer::start(std::string* error) {
  Impl& m = *impl_;
  if (m.api.empty()) m.routes();
  // Without a built page the API still serves (a PLC-side test needs no front end).
  if (m.options.static_dir.empty() || !m.http.set_mount_point("/", m.options.static_dir)) {
    const std::string missing = m.options.static_dir;
    m.http.Get("/", [missing](const httplib::Request&, httplib::Response& r) {
      r.status = 404;
      r.set_content("The page is not built (no " + missing +
                        "): run scripts/build-web.sh, or pass --web-dir.\n",
                    "text/plain");
    });
  }
  if (!m.options.report_dir.empty() && !m.http.set_mount_point("/report", m.options.report_dir)) {
    if (error) *error = "operating window: no report directory " + m.options.report_dir;
    return false;
  }
  if (m.options.port == 0) {
    const int port = m.http.bind_to_any_port(m.options.address);
    if (port <= 0) {
      if (error) *error = "operating window: cannot bind " + m.options.address;
      return false;
    }
    m.bound_port = static_cast<std::uint16_t>(port);
  } else {
    if (!m.http.bind_to_port(m.options.address, m.options.port)) {
      if (error) {
        *error = "operating window: cannot bind " + m.options.address + ":" +
                 std::to_string(m.options.port);
      }
      return false;
    }
    m.bound_port = m.options.port;
  }
  m.running.store(true);
  m.collector = std::thread([&m] { m.collect(); });
  m.listener = std::thread([&m] {
    pthread_setname_np(pthread_self(), "web-listen");
    m.http.listen_after_bind();
  });
  return true;
}

void OperatingWindowServer::stop() {
  Impl& m = *impl_;
  if (!m.running.exchange(false)) return;
  m.history.close();
  m.http.stop();
  if (m.listener.joinable()) m.listener.join();
  if (m.collector.joinable()) m.collector.join();
}

void OperatingWindowServer::publish(const fw::unit::UnitSnapshot<float>& snapshot) {
  if (!impl_->running.load(std::memory_order_relaxed)) return;
  impl_->ring->push(Sample{snapshot, now_ns()});
}

const char* default_static_dir() {
  return SERVOPNEU_WEB_DIST_DIR;
}

std::uint16_t OperatingWindowServer::port() const {
  return impl_->bound_port;
}

void OperatingWindowServer::handle(const httplib::Request& req, httplib::Response& res) {
  Impl& m = *impl_;
  if (m.api.empty()) m.routes();
  if (m.refused(req, res)) return;
  if (req.body.size() > kMaxBodyBytes) {
    reply_json(res, {{"ok", false}, {"message", "body too large"}}, 413);
    return;
  }
  for (const Impl::Route& route : m.api) {
    if (route.method == req.method && route.path == req.path) {
      try {
        route.handler(req, res);
      } catch (const std::exception& e) {
        reply_json(res, {{"ok", false}, {"message", e.what()}}, 400);
      }
      return;
    }
  }
  reply_json(res, {{"ok", false}, {"message", "no such route"}}, 404);
}

}  // namespace servopneu::io::web
