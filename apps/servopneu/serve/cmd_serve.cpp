// `servopneu serve [SCENARIO.toml] [--modbus-tcp ADDR:PORT] [--serial PATH] ...`: the
// real-time twin with the positioning unit's PLC link (Modbus TCP and RTU).
#include <cmath>
#include <csignal>
#include <fstream>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "apps/servopneu/commands.hpp"
#include "io/modbus/file_parameter_store.hpp"
#include "io/modbus/modbus_server.hpp"
#include "io/modbus/unit_gateway.hpp"
#include "io/web/operating_window_server.hpp"
#include "sim/output_files.hpp"
#include "sim/realtime_twin.hpp"
#include "sim/scenario.hpp"
#include "sim/scenario_error.hpp"

namespace servopneu::app {

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) {
  g_stop.store(true);
}

struct ServeOptions {
  std::string scenario;
  std::vector<std::string> overrides;
  std::string modbus_tcp = "127.0.0.1:1502";
  std::string serial;
  int serial_baud = 115200;
  int unit_id = 1;
  int modbus_clients = io::modbus::ModbusServerOptions{}.max_tcp_clients;
  double modbus_idle_timeout_s =
      static_cast<double>(io::modbus::ModbusServerOptions{}.tcp_idle_timeout.count()) / 1e3;
  std::string params_file;
  double duration_s = 0;
  std::string stats_json;
  std::string http = "127.0.0.1:8080";
  std::string web_dir = io::web::default_static_dir();
  std::string report_dir;
};

// "ADDR:PORT" -> address and port; false when malformed.
bool split_endpoint(const std::string& text, std::string& address, int& port) {
  const auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  address = text.substr(0, colon);
  try {
    std::size_t used = 0;
    port = std::stoi(text.substr(colon + 1), &used);
    return used == text.size() - colon - 1 && port >= 0 && port <= 65535;
  } catch (const std::exception&) {
    return false;
  }
}

int serve(const ServeOptions& options) {
  sim::Scenario scenario;
  try {
    if (options.scenario.empty()) {
      // A PLC's moves are profiled (CiA 402 profile position): jerk-limited by default.
      // The law is the unit's default (product_smc, given its nominal model by
      // configure_unit as every scenario is). Chamber pressure sensors are fitted, as on
      // the thesis's rig, so a first look at the operating window shows the pressures
      // (the laws do not read them; the supply-pressure monitor does).
      std::vector<std::string> overrides{"demand.kind=jerk_limited",
                                         "sensor.pressure_sensors=true"};
      overrides.insert(overrides.end(), options.overrides.begin(), options.overrides.end());
      scenario = sim::default_closed_loop_scenario(overrides);
    } else {
      scenario = sim::load_scenario(options.scenario, options.overrides);
    }
  } catch (const sim::ScenarioError& e) {
    std::cerr << "servopneu: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  io::modbus::ModbusServerOptions modbus;
  modbus.tcp_enabled = options.modbus_tcp != "off";
  if (modbus.tcp_enabled &&
      !split_endpoint(options.modbus_tcp, modbus.tcp_address, modbus.tcp_port)) {
    std::cerr << "servopneu: error: --modbus-tcp '" << options.modbus_tcp
              << "': expected ADDRESS:PORT (port 0-65535) or off\n";
    return kExitBadInput;
  }
  modbus.rtu_device = options.serial;
  modbus.rtu_baud = options.serial_baud;
  modbus.unit_id = options.unit_id;
  modbus.max_tcp_clients = options.modbus_clients;
  modbus.tcp_idle_timeout =
      std::chrono::milliseconds(std::llround(options.modbus_idle_timeout_s * 1e3));

  std::unique_ptr<sim::RealtimeTwin> twin;
  try {
    twin = std::make_unique<sim::RealtimeTwin>(scenario);
  } catch (const std::exception& e) {
    std::cerr << "servopneu: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  std::unique_ptr<io::modbus::FileParameterStore> store;
  if (!options.params_file.empty()) {
    store = std::make_unique<io::modbus::FileParameterStore>(options.params_file);
    // A stored set replaces the scenario's; a missing or damaged file keeps the scenario's
    // and says why (the store never half-reads); a FIFO or unreadable file is bad input.
    const io::modbus::BootLoad boot = io::modbus::load_at_boot(*store, twin->unit());
    if (boot.outcome == io::modbus::BootLoad::Outcome::refused) {
      std::cerr << "servopneu: error: --params " << boot.message << "\n";
      return kExitBadInput;
    }
    std::cerr << "servopneu: " << boot.message << "\n";
  }
  // Before any thread of the host links exists (the gateway's persistence worker is the
  // first): only what the tick works in gets locked.
  twin->lock_memory();
  io::modbus::UnitGateway<float> gateway(store.get());
  io::modbus::ModbusServer server(gateway, modbus);
  if (modbus.tcp_enabled || !modbus.rtu_device.empty()) {
    std::string error;
    if (!server.start(&error)) {
      std::cerr << "servopneu: error: " << error << "\n";
      return kExitRunFailed;
    }
  }
  io::web::WebOptions web_options{.static_dir = options.web_dir, .report_dir = options.report_dir};
  int web_port = 0;
  if (options.http != "off" && !split_endpoint(options.http, web_options.address, web_port)) {
    std::cerr << "servopneu: error: --http '" << options.http
              << "': expected ADDRESS:PORT or off\n";
    return kExitBadInput;
  }
  web_options.port = static_cast<std::uint16_t>(web_port);
  io::web::OperatingWindowServer web(gateway, web_options);
  if (std::string error; options.http != "off" && !web.start(&error)) {
    std::cerr << "servopneu: error: " << error << "\n";
    return kExitRunFailed;
  }
  twin->set_tick_hook([&gateway, &web](sim::SimUnit& unit) {
    gateway.on_tick(unit);
    web.publish(unit.snapshot());
  });

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  std::cerr << "servopneu: serving " << scenario.source << " every " << scenario.run.period_s * 1e3
            << " ms";
  if (modbus.tcp_enabled)
    std::cerr << ", Modbus TCP " << modbus.tcp_address << ":" << server.tcp_port();
  if (!modbus.rtu_device.empty()) std::cerr << ", Modbus RTU " << modbus.rtu_device;
  if (options.http != "off")
    std::cerr << ", operating window http://" << web_options.address << ":" << web.port() << "/";
  std::cerr << std::endl;

  twin->run(g_stop, options.duration_s);
  web.stop();
  server.stop();

  const sim::RealtimeStats s = twin->stats();
  const auto m = server.stats();
  // The unit's own view (input registers 100-113, the operating window), beside the host
  // loop's figures above: docs/plc.md "Two views of the tick's timing".
  const auto& t = twin->unit().snapshot().timing;
  const nlohmann::json unit_timing = {{"missed_deadlines", t.missed_deadlines},
                                      {"max_period_us", t.max_period_us},
                                      {"max_abs_jitter_us", t.max_abs_jitter_us},
                                      {"max_exec_us", t.max_exec_us}};
  nlohmann::json figures = {{"ticks", s.ticks},
                            {"missed_deadlines", s.missed_deadlines},
                            {"jitter_p50_us", s.jitter_p50_us},
                            {"jitter_p99_us", s.jitter_p99_us},
                            {"jitter_p999_us", s.jitter_p999_us},
                            {"jitter_max_us", s.jitter_max_us},
                            {"exec_max_us", s.exec_max_us},
                            {"realtime_priority", s.realtime_priority},
                            {"locked_memory_kb", s.locked_memory_kb},
                            {"unit", unit_timing},
                            {"modbus_requests", m.requests},
                            {"modbus_exceptions", m.exceptions}};
  std::cerr << "servopneu: stopped: " << figures.dump() << std::endl;
  if (!options.stats_json.empty())
    sim::write_file_atomically(options.stats_json, figures.dump(2) + "\n");
  return 0;
}

}  // namespace

void add_serve_command(CLI::App& app, int& exit_code) {
  static ServeOptions options;
  auto* cmd =
      app.add_subcommand("serve", "run the real-time twin with the PLC link (Modbus TCP/RTU)");
  cmd->add_option("scenario", options.scenario,
                  "scenario file (TOML); default: built-in dsnu25 axis");
  cmd->add_option("--set", options.overrides, "override a key: section.key=value (repeatable)");
  cmd->add_option("--modbus-tcp", options.modbus_tcp, "Modbus TCP ADDRESS:PORT, or off")
      ->capture_default_str();
  cmd->add_option("--modbus-clients", options.modbus_clients,
                  "Modbus TCP connections served at once (a new one from a connected "
                  "client's address replaces that address's longest-idle one)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--modbus-idle-timeout", options.modbus_idle_timeout_s,
                  "close a Modbus TCP connection after this many seconds without a request "
                  "(0 = never)")
      ->check(CLI::Range(0.0, 86400.0))
      ->capture_default_str();
  cmd->add_option("--serial", options.serial, "Modbus RTU on this serial device (e.g. a pty)");
  cmd->add_option("--baud", options.serial_baud, "RTU baud rate")->capture_default_str();
  cmd->add_option("--unit-id", options.unit_id, "RTU unit id")
      ->check(CLI::Range(1, 247))
      ->capture_default_str();
  cmd->add_option("--params", options.params_file,
                  "parameter store file (loaded at start, saved by holding register 100)");
  cmd->add_option("--duration", options.duration_s,
                  "stop after this many seconds (0 = at SIGINT/SIGTERM)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--http", options.http, "operating window ADDRESS:PORT, or off")
      ->capture_default_str();
  cmd->add_option("--web-dir", options.web_dir, "the built page (scripts/build-web.sh)")
      ->capture_default_str();
  cmd->add_option("--report-dir", options.report_dir,
                  "served at /report/ (e.g. a report's folder)");
  cmd->add_option("--stats-json", options.stats_json, "write the timing figures here at exit");
  cmd->callback([&exit_code] { exit_code = serve(options); });
}

}  // namespace servopneu::app
