#pragma once
// A unit on the bench's fake axis ticking every 2 ms behind a gateway, with the operating
// window's server on a free loopback port: the rig of the web server's tests.
#include <gtest/gtest.h>
#include <httplib.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "io/modbus/unit_gateway.hpp"
#include "io/web/operating_window_server.hpp"
#include "tests/firmware/unit_test_bench.hpp"

namespace servopneu::test {

class WebRig {
 public:
  WebRig() : server_(gateway_, options()) {
    using namespace std::chrono_literals;
    ticker_ = std::thread([this] {
      auto next = std::chrono::steady_clock::now();
      while (run_) {
        {
          std::lock_guard lock(mutex_);
          unit_.tick(axis_);
          gateway_.on_tick(unit_);
          server_.publish(unit_.snapshot());
          axis_.advance();
        }
        next += 2ms;
        std::this_thread::sleep_until(next);
      }
    });
    std::string error;
    started_ = server_.start(&error);
    EXPECT_TRUE(started_) << error;
  }
  ~WebRig() {
    server_.stop();
    run_ = false;
    ticker_.join();
  }
  int port() const { return server_.port(); }
  std::string host() const { return "127.0.0.1:" + std::to_string(port()); }
  std::unique_ptr<httplib::Client> client() const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port());
    c->set_connection_timeout(2, 0);
    c->set_read_timeout(3, 0);
    return c;
  }
  template <typename F>
  auto with_unit(F&& f) {
    std::lock_guard lock(mutex_);
    return f(unit_);
  }
  // A PLC's request (the Modbus server's origin).
  servopneu::fw::unit::ModbusException plc_write(std::uint16_t addr, std::uint16_t value) {
    servopneu::io::modbus::RegisterRequest r;
    r.kind = servopneu::io::modbus::RequestKind::write_holding;
    r.address = addr;
    r.count = 1;
    r.values[0] = value;
    return gateway_.transact(r).exception;
  }

 private:
  static io::web::WebOptions options() {
    io::web::WebOptions o;
    o.port = 0;
    return o;
  }
  servopneu::io::modbus::UnitGateway<float> gateway_{nullptr};
  io::web::OperatingWindowServer server_;
  std::mutex mutex_;
  FakeAxis axis_;
  servopneu::fw::unit::PositioningUnit<float> unit_;
  std::atomic<bool> run_{true};
  std::thread ticker_;
  bool started_ = false;
};

}  // namespace servopneu::test
