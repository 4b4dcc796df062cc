#include "io/modbus/modbus_server.hpp"

#include <arpa/inet.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <vector>

#include "io/modbus/pdu.hpp"

namespace servopneu::io::modbus {
namespace {

struct ContextDeleter {
  void operator()(modbus_t* ctx) const {
    modbus_close(ctx);
    modbus_free(ctx);
  }
};
using Context = std::unique_ptr<modbus_t, ContextDeleter>;

struct MappingDeleter {
  void operator()(modbus_mapping_t* m) const { modbus_mapping_free(m); }
};
using Mapping = std::unique_ptr<modbus_mapping_t, MappingDeleter>;

void set_timeouts(modbus_t* ctx, std::chrono::milliseconds byte_timeout) {
  const auto us = static_cast<std::uint32_t>(byte_timeout.count() * 1000);
  modbus_set_byte_timeout(ctx, us / 1'000'000, us % 1'000'000);
}

// A libmodbus context that reads and answers frames on a line another context opened and
// owns: freeing it leaves the line open and its settings alone.
struct ReceiverDeleter {
  void operator()(modbus_t* ctx) const { modbus_free(ctx); }
};
using Receiver = std::unique_ptr<modbus_t, ReceiverDeleter>;

std::int64_t steady_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::string peer_address(const sockaddr_storage& peer) {
  char text[INET6_ADDRSTRLEN] = "";
  if (peer.ss_family == AF_INET) {
    ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(peer).sin_addr, text, sizeof text);
  } else if (peer.ss_family == AF_INET6) {
    ::inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(peer).sin6_addr, text,
                sizeof text);
  }
  return text;
}

// Waits on the wake fd and `fds`; false when stop() was requested.
bool wait_readable(int wake_fd, std::vector<pollfd>& fds, int timeout_ms) {
  fds[0] = {wake_fd, POLLIN, 0};
  const int n = ::poll(fds.data(), fds.size(), timeout_ms);
  if (n < 0 && errno != EINTR) return false;
  return !(fds[0].revents & POLLIN);
}

}  // namespace

ModbusServer::ModbusServer(RegisterMailbox& gateway, ModbusServerOptions options)
    : gateway_(gateway), options_(std::move(options)) {}

ModbusServer::~ModbusServer() {
  stop();
}

ModbusServerStats ModbusServer::stats() const {
  return {requests_.load(), exceptions_.load(),  connections_.load(),
          rejected_.load(), idle_closed_.load(), replaced_.load()};
}

bool ModbusServer::start(std::string* error) {
  auto fail = [&](const std::string& what) {
    if (error) *error = what;
    stop();
    return false;
  };
  if (running_) return true;
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) return fail(std::string("eventfd: ") + std::strerror(errno));
  running_ = true;
  if (options_.tcp_enabled) {
    modbus_t* ctx = modbus_new_tcp(options_.tcp_address.c_str(), options_.tcp_port);
    if (ctx == nullptr) return fail("modbus_new_tcp: " + std::string(modbus_strerror(errno)));
    const int listen_fd = modbus_tcp_listen(ctx, options_.max_tcp_clients);
    if (listen_fd < 0) {
      const std::string msg = modbus_strerror(errno);
      modbus_free(ctx);
      return fail("listen on " + options_.tcp_address + ":" + std::to_string(options_.tcp_port) +
                  ": " + msg);
    }
    sockaddr_in addr{};
    socklen_t len = sizeof addr;
    ::getsockname(listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
    bound_port_ = ntohs(addr.sin_port);
    set_timeouts(ctx, options_.byte_timeout);
    modbus_set_debug(ctx, options_.debug ? TRUE : FALSE);
    tcp_thread_ = std::thread([this, listen_fd, ctx] { tcp_loop(listen_fd, ctx); });
  }
  if (!options_.rtu_device.empty()) {
    modbus_t* ctx =
        modbus_new_rtu(options_.rtu_device.c_str(), options_.rtu_baud, options_.rtu_parity,
                       options_.rtu_data_bits, options_.rtu_stop_bits);
    if (ctx == nullptr) return fail("modbus_new_rtu: " + std::string(modbus_strerror(errno)));
    if (modbus_set_slave(ctx, options_.unit_id) != 0 || modbus_connect(ctx) != 0) {
      const std::string msg = modbus_strerror(errno);
      modbus_free(ctx);
      return fail("open " + options_.rtu_device + ": " + msg);
    }
    set_timeouts(ctx, options_.byte_timeout);
    modbus_set_debug(ctx, options_.debug ? TRUE : FALSE);
    rtu_thread_ = std::thread([this, ctx] { rtu_loop(ctx); });
  }
  return true;
}

void ModbusServer::stop() {
  if (wake_fd_ >= 0) {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  }
  if (tcp_thread_.joinable()) tcp_thread_.join();
  if (rtu_thread_.joinable()) rtu_thread_.join();
  if (wake_fd_ >= 0) ::close(wake_fd_);
  wake_fd_ = -1;
  running_ = false;
}

// What the acceptor and a client's thread share about one connection.
struct ModbusServer::ClientState {
  explicit ClientState(std::string peer_address)
      : peer(std::move(peer_address)), kick_fd(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}
  ~ClientState() {
    if (kick_fd >= 0) ::close(kick_fd);
  }
  ClientState(const ClientState&) = delete;
  ClientState& operator=(const ClientState&) = delete;
  void kick() {
    kicked = true;
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(kick_fd, &one, sizeof one);
  }

  const std::string peer;  // the client's address, without the port
  const int kick_fd;       // eventfd: the acceptor closes this connection
  std::atomic<std::int64_t> last_request_ms{steady_ms()};
  std::atomic<bool> done{false};
  bool kicked = false;  // acceptor's thread only
};

// One thread accepts; each client gets its own thread and libmodbus context, so a slow or
// stalled client never holds up another, and several clients' requests reach the same
// control tick (the mailbox has a slot for each).
void ModbusServer::tcp_loop(int listen_fd, void* raw_ctx) {
  Context listener(static_cast<modbus_t*>(raw_ctx));
  struct Client {
    std::thread thread;
    std::shared_ptr<ClientState> state;
  };
  std::vector<Client> clients;
  auto reap = [&clients](bool all) {
    for (auto it = clients.begin(); it != clients.end();) {
      if (all || it->state->done.load()) {
        it->thread.join();
        it = clients.erase(it);
      } else {
        ++it;
      }
    }
  };
  // Makes room for a connection from `peer` when every slot is taken: the longest-idle
  // connection from the same address is closed. False when there is no such connection.
  auto make_room = [&](const std::string& peer) {
    int active = 0;
    ClientState* stalest = nullptr;
    for (const Client& c : clients) {
      ClientState& state = *c.state;
      if (state.kicked || state.done.load()) continue;
      ++active;
      if (state.peer == peer &&
          (stalest == nullptr || state.last_request_ms.load() < stalest->last_request_ms.load()))
        stalest = &state;
    }
    if (active < options_.max_tcp_clients) return true;
    if (stalest == nullptr || stalest->kick_fd < 0) return false;
    stalest->kick();
    replaced_ += 1;
    return true;
  };
  std::vector<pollfd> fds(2);
  while (true) {
    fds[1] = {listen_fd, POLLIN, 0};
    if (!wait_readable(wake_fd_, fds, 1000)) break;
    reap(false);
    if (!(fds[1].revents & POLLIN)) continue;
    sockaddr_storage peer{};
    socklen_t peer_len = sizeof peer;
    const int fd =
        ::accept4(listen_fd, reinterpret_cast<sockaddr*>(&peer), &peer_len, SOCK_CLOEXEC);
    if (fd < 0) continue;
    const std::string address = peer_address(peer);
    auto state = std::make_shared<ClientState>(address);
    modbus_t* ctx = nullptr;
    if (state->kick_fd < 0 || !make_room(address) ||
        (ctx = modbus_new_tcp(options_.tcp_address.c_str(), options_.tcp_port)) == nullptr) {
      ::close(fd);
      rejected_ += 1;
      continue;
    }
    set_timeouts(ctx, options_.byte_timeout);
    modbus_set_debug(ctx, options_.debug ? TRUE : FALSE);
    modbus_set_socket(ctx, fd);
    connections_ += 1;
    clients.push_back({std::thread([this, ctx, fd, state] {
                         client_loop(ctx, fd, *state);
                         state->done.store(true);
                       }),
                       state});
  }
  reap(true);
  ::close(listen_fd);
  modbus_set_socket(listener.get(), -1);
}

void ModbusServer::client_loop(void* raw_ctx, int fd, ClientState& state) {
  Context ctx(static_cast<modbus_t*>(raw_ctx));  // closes fd when the client goes
  const std::int64_t idle_limit_ms = options_.tcp_idle_timeout.count();
  std::uint8_t frame[MODBUS_TCP_MAX_ADU_LENGTH];
  while (true) {
    int timeout_ms = -1;
    if (idle_limit_ms > 0) {
      const std::int64_t idle_ms = steady_ms() - state.last_request_ms.load();
      if (idle_ms >= idle_limit_ms) {
        idle_closed_ += 1;
        break;
      }
      timeout_ms = static_cast<int>(idle_limit_ms - idle_ms);
    }
    pollfd fds[3] = {{wake_fd_, POLLIN, 0}, {state.kick_fd, POLLIN, 0}, {fd, POLLIN, 0}};
    const int n = ::poll(fds, 3, timeout_ms);
    if (n < 0 && errno != EINTR) break;
    if ((fds[0].revents | fds[1].revents) & POLLIN) break;  // stop(), or replaced
    if (!(fds[2].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    const int rc = modbus_receive(ctx.get(), frame);
    if (rc > 0) {
      state.last_request_ms = steady_ms();
      handle(ctx.get(), frame, rc, false);
    } else if (rc < 0) {
      break;  // peer closed, reset, or a frame that cannot be framed
    }
  }
}

// libmodbus's RTU server, on a frame for another unit, expects that unit's reply next and
// skips the next frame whatever it is and whenever it comes (modbus-rtu.c,
// confirmation_to_ignore). With that unit absent, the skipped frame is the master's next
// request, maybe for us. So the skip is bounded in time: when the reply window passes in
// silence, a fresh receiving context (no frame to skip) takes over the line.
void ModbusServer::rtu_loop(void* raw_ctx) {
  Context line(static_cast<modbus_t*>(raw_ctx));  // owns the device and restores its settings
  const int line_fd = modbus_get_socket(line.get());
  auto new_receiver = [&]() -> Receiver {
    modbus_t* ctx =
        modbus_new_rtu(options_.rtu_device.c_str(), options_.rtu_baud, options_.rtu_parity,
                       options_.rtu_data_bits, options_.rtu_stop_bits);
    if (ctx == nullptr) return nullptr;
    modbus_set_slave(ctx, options_.unit_id);
    modbus_set_socket(ctx, line_fd);
    set_timeouts(ctx, options_.byte_timeout);
    modbus_set_debug(ctx, options_.debug ? TRUE : FALSE);
    return Receiver(ctx);
  };
  Receiver receiver = new_receiver();
  if (!receiver) return;
  bool skipping_other_reply = false;  // libmodbus will skip the next frame
  std::int64_t reply_window_end_ms = 0;
  std::vector<pollfd> fds(2);
  std::uint8_t frame[MODBUS_RTU_MAX_ADU_LENGTH];
  while (true) {
    int timeout_ms = -1;
    if (skipping_other_reply) {
      timeout_ms = static_cast<int>(std::max<std::int64_t>(0, reply_window_end_ms - steady_ms()));
    }
    fds[1] = {line_fd, POLLIN, 0};
    if (!wait_readable(wake_fd_, fds, timeout_ms)) break;
    if (fds[1].revents & (POLLHUP | POLLERR | POLLNVAL)) {
      // No peer on the line (a pty whose other end is closed): wait instead of spinning.
      std::vector<pollfd> wake_only(1);
      if (!wait_readable(wake_fd_, wake_only, 100)) break;
      continue;
    }
    if (!(fds[1].revents & POLLIN)) {
      if (skipping_other_reply && steady_ms() >= reply_window_end_ms) {
        if (Receiver fresh = new_receiver()) receiver = std::move(fresh);
        skipping_other_reply = false;  // the other unit did not answer
      }
      continue;
    }
    const int rc = modbus_receive(receiver.get(), frame);
    if (rc > 0) {
      handle(receiver.get(), frame, rc, true);
    } else if (rc == 0) {
      // Either the skipped reply (libmodbus is back to requests) or a request for another
      // unit (libmodbus now skips the next frame).
      skipping_other_reply = !skipping_other_reply;
      reply_window_end_ms = steady_ms() + options_.rtu_other_unit_reply_window.count();
    } else {
      modbus_flush(receiver.get());  // bad CRC or a torn frame: resynchronise on the next one
      skipping_other_reply = false;
    }
  }
}

void ModbusServer::handle(void* raw_ctx, const std::uint8_t* frame, int length, bool rtu) {
  auto* ctx = static_cast<modbus_t*>(raw_ctx);
  requests_ += 1;
  const int offset = modbus_get_header_length(ctx);
  const int pdu_length = length - offset - (rtu ? 2 : 0);  // RTU frames end in a CRC
  const bool broadcast = rtu && frame[0] == MODBUS_BROADCAST_ADDRESS;
  RegisterRequest request;
  ModbusException e = pdu_length > 0
                          ? parse_pdu(frame + offset, static_cast<std::size_t>(pdu_length), request)
                          : ModbusException::illegal_function;
  RegisterReply reply;
  // A broadcast may not change parameters (docs/plc.md "Who may write what").
  request.origin = broadcast ? RequestOrigin::plc_broadcast : RequestOrigin::plc;
  if (e == ModbusException::none) {
    if (broadcast && request.kind != RequestKind::write_holding) return;  // reads need a reply
    reply = gateway_.transact(request);
    e = reply.exception;
  }
  if (broadcast) return;  // RTU broadcasts are never answered
  if (e != ModbusException::none) {
    exceptions_ += 1;
    modbus_reply_exception(ctx, frame, static_cast<unsigned>(e));
    return;
  }
  // Format the reply with a mapping that holds exactly the registers of this request.
  const bool input = request.kind == RequestKind::read_input;
  Mapping map(modbus_mapping_new_start_address(
      0, 0, 0, 0, input ? 0 : request.address, input ? 0 : request.count,
      input ? request.address : 0, input ? request.count : 0));
  if (!map) {
    exceptions_ += 1;
    modbus_reply_exception(ctx, frame, MODBUS_EXCEPTION_SLAVE_OR_SERVER_FAILURE);
    return;
  }
  std::uint16_t* regs = input ? map->tab_input_registers : map->tab_registers;
  if (request.kind != RequestKind::write_holding) {
    std::copy_n(reply.values.begin(), request.count, regs);
  }
  modbus_reply(ctx, frame, length, map.get());
}

}  // namespace servopneu::io::modbus
