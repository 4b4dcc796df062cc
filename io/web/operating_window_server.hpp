#pragma once
// The operating window's HTTP server (cpp-httplib): the built page, a server-sent-event
// stream of every tick's sample, the unit's state, commands and parameters through the
// gateway's register mailbox, and recordings as CSV.
//
//   OperatingWindowServer web(gateway, options);
//   web.start(&error);
//   every tick, after unit.tick(hal):  web.publish(unit.snapshot());   // never blocks
//   web.stop();                        // before the gateway goes away
#include <atomic>
#include <memory>
#include <string>
#include <thread>

#include "firmware/unit/unit_snapshot.hpp"
#include "io/modbus/unit_gateway.hpp"
#include "io/web/web_options.hpp"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace servopneu::io::web {

class OperatingWindowServer {
 public:
  OperatingWindowServer(modbus::UnitGateway<float>& gateway, WebOptions options);
  ~OperatingWindowServer();
  OperatingWindowServer(const OperatingWindowServer&) = delete;
  OperatingWindowServer& operator=(const OperatingWindowServer&) = delete;

  // Binds and starts serving; false with `error` set when the address is taken.
  bool start(std::string* error);
  void stop();

  // Tick thread, once per tick. Lock-free; a sample that finds the queue full (the
  // collector stalled for seconds) is dropped and counted (/api/stats).
  void publish(const fw::unit::UnitSnapshot<float>& snapshot);

  // The port actually bound (useful with port 0).
  std::uint16_t port() const;

  // One API request through the same guard and handlers as the network, without a socket
  // (tests/fuzz/http_api_fuzz.cpp). The stream route only sets up its provider.
  void handle(const httplib::Request& req, httplib::Response& res);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace servopneu::io::web
