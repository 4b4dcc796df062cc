// Modbus TCP connection slots: idle connections are closed after the idle timeout, and a
// client that reconnects (same address) replaces its stale connection when all slots are
// taken, while a stranger is still turned away. Clients come from distinct loopback
// addresses (127.0.0.x) to tell them apart.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <thread>

#include "tests/io/modbus_test_rig.hpp"

namespace {

using servopneu::io::modbus::ModbusServerOptions;
using servopneu::test::Client;
using servopneu::test::ModbusRig;
using namespace std::chrono_literals;

// A TCP connection to the rig from `source` (a 127.0.0.x address); -1 on failure.
int connect_from(const char* source, int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  ::inet_pton(AF_INET, source, &local.sin_addr);
  sockaddr_in server{};
  server.sin_family = AF_INET;
  server.sin_port = htons(static_cast<std::uint16_t>(port));
  server.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local) != 0 ||
      ::connect(fd, reinterpret_cast<sockaddr*>(&server), sizeof server) != 0) {
    if (fd >= 0) ::close(fd);
    return -1;
  }
  return fd;
}

// A libmodbus client over a connection made by connect_from.
Client client_from(const char* source, int port) {
  const int fd = connect_from(source, port);
  if (fd < 0) return nullptr;
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", port);
  modbus_set_socket(ctx, fd);
  modbus_set_response_timeout(ctx, 1, 0);
  return Client(ctx);
}

bool answers(modbus_t* c) {
  std::uint16_t r = 0;
  return modbus_read_registers(c, 0, 1, &r) == 1;
}

// True when the server has closed the connection (end of file within a second).
bool closed_by_server(int fd) {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 1000) <= 0) return false;
  char byte = 0;
  return ::recv(fd, &byte, 1, MSG_DONTWAIT) == 0;
}

TEST(ModbusConnectionLimits, IdleConnectionsAreClosedAndFreeTheirSlots) {
  ModbusServerOptions o;
  o.max_tcp_clients = 2;
  o.tcp_idle_timeout = 300ms;
  ModbusRig rig(o);
  ASSERT_TRUE(rig.start());
  // Two connections that never send anything take both slots.
  const int idle_a = connect_from("127.0.0.2", rig.port());
  const int idle_b = connect_from("127.0.0.3", rig.port());
  ASSERT_GE(idle_a, 0);
  ASSERT_GE(idle_b, 0);
  EXPECT_TRUE(closed_by_server(idle_a));
  EXPECT_TRUE(closed_by_server(idle_b));
  ::close(idle_a);
  ::close(idle_b);
  Client c = client_from("127.0.0.4", rig.port());
  ASSERT_TRUE(c);
  EXPECT_TRUE(answers(c.get()));
  EXPECT_GE(rig.server().stats().idle_closed_connections, 2u);
  // A client that keeps asking is never idle.
  for (int i = 0; i < 8; ++i) {
    std::this_thread::sleep_for(100ms);
    ASSERT_TRUE(answers(c.get())) << i;
  }
}

TEST(ModbusConnectionLimits, AReconnectingClientReplacesItsStaleConnection) {
  ModbusServerOptions o;
  o.max_tcp_clients = 2;
  o.tcp_idle_timeout = 0ms;  // never: only the replacement frees a slot here
  ModbusRig rig(o);
  ASSERT_TRUE(rig.start());
  const int stale = connect_from("127.0.0.2", rig.port());  // a PLC whose link dropped
  ASSERT_GE(stale, 0);
  Client other = client_from("127.0.0.3", rig.port());
  ASSERT_TRUE(other);
  ASSERT_TRUE(answers(other.get()));
  // The PLC comes back from the same address: served, its stale connection closed.
  Client again = client_from("127.0.0.2", rig.port());
  ASSERT_TRUE(again);
  EXPECT_TRUE(answers(again.get()));
  EXPECT_TRUE(closed_by_server(stale));
  ::close(stale);
  EXPECT_TRUE(answers(other.get()));
  EXPECT_EQ(rig.server().stats().replaced_connections, 1u);
  // An address with no connection gets no slot and takes none.
  Client stranger = client_from("127.0.0.4", rig.port());
  if (stranger) {
    EXPECT_FALSE(answers(stranger.get()));
  }
  EXPECT_TRUE(answers(again.get()));
  EXPECT_TRUE(answers(other.get()));
}

}  // namespace
