// The operating window's server under attack (issue: hardening): DNS rebinding, page
// requests feeding the PLC's watchdog, oversized bodies, stream floods, absurd query
// values and made-up page ids. A unit on the bench's fake axis ticks every 2 ms behind a
// gateway; the server listens on a free loopback port.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "io/modbus/unit_gateway.hpp"
#include "io/web/operating_window_server.hpp"
#include "io/web/request_guard.hpp"
#include "tests/io/web_rig.hpp"

namespace {

using namespace std::chrono_literals;
using json = nlohmann::json;
namespace fw = servopneu::fw;
namespace web = servopneu::io::web;
using servopneu::test::WebRig;

std::string json_command(const char* name) {
  return json{{"command", name}}.dump();
}

// Sends `request` on a raw connection and returns what came back within `wait`.
std::string raw_exchange(int port, const std::string& request, std::chrono::milliseconds wait) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    return "";
  }
  timeval tv{};
  tv.tv_sec = wait.count() / 1000;
  tv.tv_usec = static_cast<long>((wait.count() % 1000) * 1000);
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  [[maybe_unused]] const ssize_t sent = ::send(fd, request.data(), request.size(), MSG_NOSIGNAL);
  char buf[2048];
  const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
  ::close(fd);
  return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
}

TEST(RequestGuard, OnlyThisServersOwnNamesAreAccepted) {
  EXPECT_TRUE(web::host_is_this_server("127.0.0.1:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(web::host_is_this_server("LocalHost:8080", "127.0.0.1", 8080));
  EXPECT_TRUE(web::host_is_this_server("[::1]:8080", "::1", 8080));
  EXPECT_TRUE(web::host_is_this_server("192.168.1.5:8080", "192.168.1.5", 8080));
  EXPECT_FALSE(web::host_is_this_server("127.0.0.1:8081", "127.0.0.1", 8080));
  EXPECT_FALSE(web::host_is_this_server("attacker.example:8080", "127.0.0.1", 8080));
  EXPECT_FALSE(web::host_is_this_server("localhost.attacker.example:8080", "127.0.0.1", 8080));
  EXPECT_FALSE(web::host_is_this_server("", "127.0.0.1", 8080));
}

TEST(OperatingWindowGuard, DnsRebindingCanNeitherReadNorCommand) {
  WebRig rig;
  auto c = rig.client();
  // What a page on attacker.example sends after its name re-resolved to 127.0.0.1: its
  // own name as Host and as Origin, so Origin == "http://" + Host.
  const std::string evil = "attacker.example:" + std::to_string(rig.port());
  const httplib::Headers rebound = {{"Host", evil}, {"Origin", "http://" + evil}};
  for (const char* path : {"/api/state", "/api/parameters", "/api/record", "/api/stats", "/"}) {
    auto r = c->Get(path, rebound);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
    EXPECT_NE(r->body.find("is not this server"), std::string::npos) << r->body;
  }
  auto r = c->Post("/api/command", rebound, json_command("enable"), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
  std::this_thread::sleep_for(50ms);
  EXPECT_NE(rig.with_unit([](auto& u) { return u.state(); }),
            fw::unit::DriveState::operation_enabled);
  // The server's own names still work.
  for (const std::string& host : {rig.host(), "localhost:" + std::to_string(rig.port())}) {
    auto ok = c->Get("/api/state", {{"Host", host}});
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 200) << host << ": " << ok->body;
  }
}

TEST(OperatingWindowGuard, PagePollsDoNotFeedThePlcWatchdog) {
  WebRig rig;
  auto c = rig.client();
  std::this_thread::sleep_for(30ms);
  auto r = c->Post("/api/command", json_command("enable"), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  // The PLC arms a 100 ms watchdog, then goes quiet; only the page keeps polling.
  ASSERT_EQ(rig.plc_write(16, 100), fw::unit::ModbusException::none);
  const auto end = std::chrono::steady_clock::now() + 600ms;
  while (std::chrono::steady_clock::now() < end) {
    auto p = c->Get("/api/parameters");
    ASSERT_TRUE(p);
    EXPECT_EQ(p->status, 200);
    std::this_thread::sleep_for(20ms);
  }
  const auto code = rig.with_unit([](auto& u) { return u.snapshot().error_code; });
  EXPECT_EQ(code, fw::unit::ErrorCode::communication_watchdog)
      << "a page polling /api/parameters hid a dead PLC";
}

TEST(OperatingWindowGuard, ForeignWritesAreRefusedBeforeTheirBodyIsRead) {
  WebRig rig;
  // Headers announce 200 MB; none of it is sent. The refusal must come from the headers.
  const std::string request =
      "POST /api/command HTTP/1.1\r\nHost: attacker.example:" + std::to_string(rig.port()) +
      "\r\nContent-Type: text/plain\r\nContent-Length: 200000000\r\n\r\n";
  const std::string reply = raw_exchange(rig.port(), request, 2000ms);
  EXPECT_EQ(reply.rfind("HTTP/1.1 403", 0), 0u) << "reply: '" << reply << "'";
}

TEST(OperatingWindowGuard, ARefusalEchoingBytesThatAreNotUtf8IsStillARefusal) {
  WebRig rig;
  // The refusal names the Host it got; a Host that is not UTF-8 must not turn it into an
  // internal error (found by the HTTP API fuzzer).
  const std::string reply = raw_exchange(
      rig.port(), "GET /api/state HTTP/1.1\r\nHost: \xff\xfe:1\r\nConnection: close\r\n\r\n",
      2000ms);
  EXPECT_EQ(reply.rfind("HTTP/1.1 403", 0), 0u) << "reply: '" << reply << "'";
}

TEST(OperatingWindowGuard, OversizedBodiesAreRefused) {
  WebRig rig;
  auto c = rig.client();
  const std::string big((1 << 20) + 1, ' ');  // one byte over the server's 1 MiB
  auto r = c->Post("/api/parameters", big, "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413);
}

TEST(OperatingWindowGuard, StreamFloodLeavesStateAndHaltAnswerable) {
  WebRig rig;
  constexpr int kFlood = 40;  // more streams than the server has threads
  std::atomic<bool> stop{false};
  std::atomic<int> streaming{0};
  std::atomic<int> refused{0};
  std::vector<std::thread> streams;
  for (int i = 0; i < kFlood; ++i) {
    streams.emplace_back([&] {
      httplib::Client s("127.0.0.1", rig.port());
      s.set_read_timeout(20, 0);
      bool counted = false;
      int status = 0;
      s.Get(
          "/api/stream",
          [&](const httplib::Response& head) {
            status = head.status;
            if (status == 503) refused += 1;
            return true;
          },
          [&](const char*, std::size_t) {
            if (status == 200 && !counted) streaming += 1;
            counted = true;
            return !stop.load();
          });
    });
  }
  // Every flood request answered one way or the other (a stream or a 503), under load too.
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (streaming + refused < kFlood && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(20ms);
  }
  auto c = rig.client();
  const auto t0 = std::chrono::steady_clock::now();
  auto state = c->Get("/api/state");
  auto halt = c->Post("/api/command", json_command("halt"), "application/json");
  const auto took = std::chrono::steady_clock::now() - t0;
  stop = true;
  for (auto& t : streams) t.join();
  EXPECT_EQ(streaming + refused, kFlood) << "flood requests left waiting for a thread";
  ASSERT_TRUE(state) << "state timed out behind the streams";
  EXPECT_EQ(state->status, 200);
  ASSERT_TRUE(halt) << "halt timed out behind the streams";
  EXPECT_LT(took, 2s);
  EXPECT_GT(refused.load(), 0) << "no stream was refused";
  EXPECT_LE(streaming.load(), 8);
}

TEST(OperatingWindowGuard, RecordQueryIsValidated) {
  WebRig rig;
  auto c = rig.client();
  for (const char* q : {"/api/record?seconds=1e308", "/api/record?seconds=-1",
                        "/api/record?seconds=abc", "/api/record?seconds=nan", "/api/record?from=-5",
                        "/api/record?from=1.5", "/api/stream?backlog=1e30"}) {
    auto r = c->Get(q);
    ASSERT_TRUE(r) << q;
    EXPECT_EQ(r->status, 400) << q << ": " << r->body;
    EXPECT_NE(r->body.find("allowed"), std::string::npos) << q << ": " << r->body;
  }
  auto ok = c->Get("/api/record?seconds=1");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
}

TEST(OperatingWindowGuard, MadeUpPageIdsDoNotGrowTheFigures) {
  WebRig rig;
  auto c = rig.client();
  for (int id = 1000; id < 1300; ++id) {
    const json body = {{"page", id}, {"latency_ms", {1.0}}};
    auto r = c->Post("/api/latency", body.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404);
  }
  auto bad = c->Post("/api/latency", R"({"page": -1, "latency_ms": [1]})", "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  auto stats = c->Get("/api/stats");
  ASSERT_TRUE(stats);
  EXPECT_EQ(json::parse(stats->body)["pages"].size(), 0u);
}

}  // namespace
