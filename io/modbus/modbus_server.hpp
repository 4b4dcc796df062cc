#pragma once
// Modbus TCP (several clients at once) and Modbus RTU (a serial device) in front of a
// unit's register map. Each transport runs on its own thread: it receives a frame with
// libmodbus (TCP: a thread per client connection), parses the PDU itself (pdu.hpp), hands the
// request to the control tick through the RegisterMailbox (a UnitGateway) and answers with the
// register data or the exception the map returned. libmodbus's own register mapping is used only to
// format a reply, never to decide one. The control loop is never blocked by the network: the
// mailbox is the only thing shared, and the tick side of it never waits.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>

#include "io/modbus/register_mailbox.hpp"

namespace servopneu::io::modbus {

struct ModbusServerOptions {
  // TCP: docs/plc.md defaults, 127.0.0.1:1502 (502 needs privileges). Port 0 = any free port.
  bool tcp_enabled = true;
  std::string tcp_address = "127.0.0.1";
  int tcp_port = 1502;
  // Connections served at once. When all are taken, a new connection from the address of
  // a connected client replaces that address's longest-idle one (a PLC that reconnects
  // after a cable pull or a reboot, its old connection half-open); from any other address
  // it is accepted and closed at once.
  int max_tcp_clients = 8;
  // A connection that sends no request for this long is closed (0 = never), so that dead
  // or forgotten connections do not hold the slots.
  std::chrono::milliseconds tcp_idle_timeout{60'000};
  // RTU: a serial device path (e.g. /dev/ttyUSB0 or a pty); empty = no RTU.
  std::string rtu_device;
  int rtu_baud = 115200;
  char rtu_parity = 'N';
  int rtu_data_bits = 8;
  int rtu_stop_bits = 1;
  int unit_id = 1;  // RTU address; TCP answers any unit id (a direct-attached server)
  // Longest gap inside one frame before it is dropped (a stalled client cannot hold the
  // server longer than this).
  std::chrono::milliseconds byte_timeout{200};
  // RTU: after a request to another unit, a frame that arrives within this window is taken
  // for that unit's reply and skipped; once the window has passed in silence the unit is
  // taken to be absent and the next frame is read as a request again (libmodbus alone
  // would skip the next frame whenever it comes, losing our next request).
  std::chrono::milliseconds rtu_other_unit_reply_window{50};
  bool debug = false;  // libmodbus's frame dump on stdout
};

struct ModbusServerStats {
  std::uint64_t requests = 0;
  std::uint64_t exceptions = 0;
  std::uint64_t tcp_connections = 0;
  std::uint64_t rejected_connections = 0;
  std::uint64_t idle_closed_connections = 0;
  std::uint64_t replaced_connections = 0;
};

class ModbusServer {
 public:
  ModbusServer(RegisterMailbox& gateway, ModbusServerOptions options);
  ~ModbusServer();
  ModbusServer(const ModbusServer&) = delete;
  ModbusServer& operator=(const ModbusServer&) = delete;

  // Binds / opens the transports and starts their threads. False with a message when a
  // transport cannot be opened (nothing is left running then).
  bool start(std::string* error = nullptr);
  void stop();
  bool running() const { return running_; }

  int tcp_port() const { return bound_port_; }  // the bound port (useful with port 0)
  ModbusServerStats stats() const;

 private:
  struct ClientState;
  void tcp_loop(int listen_fd, void* ctx);
  void client_loop(void* ctx, int fd, ClientState& state);
  void rtu_loop(void* ctx);
  // Answers one received frame on `ctx` (a modbus_t*).
  void handle(void* ctx, const std::uint8_t* frame, int length, bool rtu);

  RegisterMailbox& gateway_;
  ModbusServerOptions options_;
  int wake_fd_ = -1;  // eventfd: wakes both loops for stop()
  int bound_port_ = 0;
  bool running_ = false;
  std::thread tcp_thread_;
  std::thread rtu_thread_;
  std::atomic<std::uint64_t> requests_{0};
  std::atomic<std::uint64_t> exceptions_{0};
  std::atomic<std::uint64_t> connections_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> idle_closed_{0};
  std::atomic<std::uint64_t> replaced_{0};
};

}  // namespace servopneu::io::modbus
