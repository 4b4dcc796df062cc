#pragma once
// A running unit for the Modbus tests: the fake axis of tests/firmware/unit_test_bench.hpp
// ticked every 2 ms of wall clock on its own thread (tick, then gateway), as the lead's
// real-time runner does, and a Modbus server in front of it on a free loopback port.
#include <modbus/modbus.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "io/modbus/modbus_server.hpp"
#include "io/modbus/unit_gateway.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace servopneu::test {

class ModbusRig {
 public:
  explicit ModbusRig(io::modbus::ModbusServerOptions options = {},
                     fw::unit::ParameterStore* store = nullptr, bool tick = true)
      : gateway_(store, std::chrono::milliseconds(300)), options_(std::move(options)) {
    options_.tcp_port = 0;
    server_ = std::make_unique<io::modbus::ModbusServer>(gateway_, options_);
    if (tick) start_ticking();
  }
  ~ModbusRig() {
    server_->stop();
    stop_ticking();
  }

  bool start(std::string* error = nullptr) { return server_->start(error); }
  int port() const { return server_->tcp_port(); }
  io::modbus::ModbusServer& server() { return *server_; }

  void start_ticking() {
    run_ = true;
    ticker_ = std::thread([this] {
      auto next = std::chrono::steady_clock::now();
      while (run_) {
        {
          std::lock_guard lock(unit_mutex_);
          unit_.tick(axis_);
          gateway_.on_tick(unit_);
          axis_.advance();
        }
        next += std::chrono::milliseconds(2);
        std::this_thread::sleep_until(next);
      }
    });
  }
  void stop_ticking() {
    run_ = false;
    if (ticker_.joinable()) ticker_.join();
  }

  // Runs f(unit, axis) between ticks.
  template <typename F>
  auto with_unit(F&& f) {
    std::lock_guard lock(unit_mutex_);
    return f(unit_, axis_);
  }

  // A connected libmodbus TCP client (caller frees with modbus_close + modbus_free).
  modbus_t* connect_client() const {
    modbus_t* ctx = modbus_new_tcp("127.0.0.1", port());
    if (ctx == nullptr) return nullptr;
    modbus_set_response_timeout(ctx, 2, 0);
    if (modbus_connect(ctx) != 0) {
      modbus_free(ctx);
      return nullptr;
    }
    return ctx;
  }

 private:
  io::modbus::UnitGateway<float> gateway_;
  io::modbus::ModbusServerOptions options_;
  std::unique_ptr<io::modbus::ModbusServer> server_;
  std::mutex unit_mutex_;
  FakeAxis axis_;
  fw::unit::PositioningUnit<float> unit_;
  std::atomic<bool> run_{false};
  std::thread ticker_;
};

struct ClientCloser {
  void operator()(modbus_t* ctx) const {
    if (ctx == nullptr) return;
    modbus_close(ctx);
    modbus_free(ctx);
  }
};
using Client = std::unique_ptr<modbus_t, ClientCloser>;

}  // namespace servopneu::test
