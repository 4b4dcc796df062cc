// libFuzzer target: arbitrary requests through the operating window's guard and API
// handlers (OperatingWindowServer::handle, the same path the network takes after
// cpp-httplib has parsed a request), against a unit that ticks on its own thread on the
// test bench's fake axis, as in `servopneu serve`.
// Input: requests separated by NUL bytes, each in a small HTTP-like text form:
//   METHOD TARGET            (TARGET = path[?name=value&...])
//   Header: value            (any number of lines)
//                            (an empty line)
//   body
// Oracles, each a crash when violated (ASan and UBSan catch the rest, e.g. a float cast
// out of range):
//   - every answer has a status the API documents, and a JSON answer parses;
//   - a request whose Host is not this server is refused (403) and writes nothing;
//   - the valve never gets a non-finite command.
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <thread>

#include "io/modbus/unit_gateway.hpp"
#include "io/web/operating_window_server.hpp"
#include "io/web/request_guard.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace {

namespace web = servopneu::io::web;
constexpr std::uint16_t kPort = 8080;

void check(bool ok) {
  if (!ok) __builtin_trap();
}

// One server, gateway and ticking unit for the whole run (a unit per input would spend
// the time on thread start-up, not on the handlers).
struct Rig {
  servopneu::io::modbus::UnitGateway<float> gateway{nullptr, std::chrono::milliseconds(200)};
  web::OperatingWindowServer server{gateway, [] {
                                      web::WebOptions o;
                                      o.port = kPort;  // not bound: handle() only
                                      o.history_samples = 2000;
                                      return o;
                                    }()};
  servopneu::test::FakeAxis axis;
  servopneu::fw::unit::PositioningUnit<float> unit;
  std::atomic<bool> bad_command{false};
  std::thread ticker;

  Rig() {
    ticker = std::thread([this] {
      for (;;) {
        unit.tick(axis);
        gateway.on_tick(unit);
        server.publish(unit.snapshot());
        if (!std::isfinite(unit.snapshot().u)) bad_command = true;
        axis.advance();
        // As fast as it goes: a command waits a few ticks, the fuzzer should not.
        std::this_thread::yield();
      }
    });
    ticker.detach();  // lives as long as the process
  }
};

Rig& rig() {
  static Rig* r = new Rig();  // never destroyed: the ticker runs until exit
  return *r;
}

std::string_view next_line(std::string_view& text) {
  const std::size_t n = text.find('\n');
  const std::string_view line = text.substr(0, n);
  text = n == std::string_view::npos ? std::string_view() : text.substr(n + 1);
  return line;
}

httplib::Request parse(std::string_view text) {
  httplib::Request req;
  const std::string_view first = next_line(text);
  const std::size_t space = first.find(' ');
  req.method = std::string(first.substr(0, space));
  const std::string_view target =
      space == std::string_view::npos ? std::string_view() : first.substr(space + 1);
  const std::size_t q = target.find('?');
  req.path = std::string(target.substr(0, q));
  if (q != std::string_view::npos) {
    std::string_view query = target.substr(q + 1);
    while (!query.empty()) {
      const std::size_t amp = query.find('&');
      const std::string_view pair = query.substr(0, amp);
      const std::size_t eq = pair.find('=');
      req.params.emplace(std::string(pair.substr(0, eq)),
                         eq == std::string_view::npos ? "" : std::string(pair.substr(eq + 1)));
      query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
    }
  }
  for (std::string_view line = next_line(text); !line.empty(); line = next_line(text)) {
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) continue;
    std::string_view value = line.substr(colon + 1);
    while (!value.empty() && value.front() == ' ') value.remove_prefix(1);
    req.headers.emplace(std::string(line.substr(0, colon)), std::string(value));
  }
  req.body = std::string(text);
  req.local_addr = "127.0.0.1";
  return req;
}

// Holding 0 through the mailbox: what every command the page sends starts with.
std::uint16_t controlword(Rig& r) {
  servopneu::io::modbus::RegisterRequest q;
  q.address = 0;
  q.count = 1;
  return r.gateway.transact(q).values[0];
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Rig& r = rig();
  std::string_view input(reinterpret_cast<const char*>(data), size);
  for (int requests = 0; requests < 8 && !input.empty(); ++requests) {
    const std::size_t end = input.find('\0');
    const httplib::Request req = parse(input.substr(0, end));
    input = end == std::string_view::npos ? std::string_view() : input.substr(end + 1);

    const std::uint16_t controlword_before = controlword(r);
    httplib::Response res;
    r.server.handle(req, res);

    const int s = res.status == -1 ? 200 : res.status;  // httplib's default: 200
    check(s == 200 || s == 400 || s == 403 || s == 404 || s == 409 || s == 413 || s == 503);
    if (res.get_header_value("Content-Type") == "application/json") {
      check(!nlohmann::json::parse(res.body, nullptr, false).is_discarded());
    }
    const bool own_host =
        web::host_is_this_server(req.get_header_value("Host"), req.local_addr, kPort);
    if (!own_host) {
      check(s == 403);
      check(controlword(r) == controlword_before);  // it never reached the unit
    }
    check(!r.bad_command.load());
  }
  return 0;
}
