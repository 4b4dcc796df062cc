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
  return {requests_.load(), exceptions_.load(), connections_.load(), rejected_.load()};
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

// One thread accepts; each client gets its own thread and libmodbus context, so a slow or
// stalled client never holds up another, and several clients' requests reach the same
// control tick (the mailbox has a slot for each).
void ModbusServer::tcp_loop(int listen_fd, void* raw_ctx) {
  Context listener(static_cast<modbus_t*>(raw_ctx));
  struct Client {
    std::thread thread;
    std::shared_ptr<std::atomic<bool>> done;
  };
  std::vector<Client> clients;
  auto reap = [&clients](bool all) {
    for (auto it = clients.begin(); it != clients.end();) {
      if (all || it->done->load()) {
        it->thread.join();
        it = clients.erase(it);
      } else {
        ++it;
      }
    }
  };
  std::vector<pollfd> fds(2);
  while (true) {
    fds[1] = {listen_fd, POLLIN, 0};
    if (!wait_readable(wake_fd_, fds, 1000)) break;
    reap(false);
    if (!(fds[1].revents & POLLIN)) continue;
    const int fd = ::accept4(listen_fd, nullptr, nullptr, SOCK_CLOEXEC);
    if (fd < 0) continue;
    if (static_cast<int>(clients.size()) >= options_.max_tcp_clients) {
      ::close(fd);
      rejected_ += 1;
      continue;
    }
    modbus_t* ctx = modbus_new_tcp(options_.tcp_address.c_str(), options_.tcp_port);
    if (ctx == nullptr) {
      ::close(fd);
      rejected_ += 1;
      continue;
    }
    set_timeouts(ctx, options_.byte_timeout);
    modbus_set_debug(ctx, options_.debug ? TRUE : FALSE);
    modbus_set_socket(ctx, fd);
    connections_ += 1;
    auto done = std::make_shared<std::atomic<bool>>(false);
    clients.push_back({std::thread([this, ctx, fd, done] {
                         client_loop(ctx, fd);
                         done->store(true);
                       }),
                       done});
  }
  reap(true);
  ::close(listen_fd);
  modbus_set_socket(listener.get(), -1);
}

void ModbusServer::client_loop(void* raw_ctx, int fd) {
  Context ctx(static_cast<modbus_t*>(raw_ctx));  // closes fd when the client goes
  std::vector<pollfd> fds(2);
  std::uint8_t frame[MODBUS_TCP_MAX_ADU_LENGTH];
  while (true) {
    fds[1] = {fd, POLLIN, 0};
    if (!wait_readable(wake_fd_, fds, -1)) break;
    if (!(fds[1].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    const int rc = modbus_receive(ctx.get(), frame);
    if (rc > 0) {
      handle(ctx.get(), frame, rc, false);
    } else if (rc < 0) {
      break;  // peer closed, reset, or a frame that cannot be framed
    }
  }
}

void ModbusServer::rtu_loop(void* raw_ctx) {
  Context ctx(static_cast<modbus_t*>(raw_ctx));
  std::vector<pollfd> fds(2);
  std::uint8_t frame[MODBUS_RTU_MAX_ADU_LENGTH];
  while (true) {
    fds[1] = {modbus_get_socket(ctx.get()), POLLIN, 0};
    if (!wait_readable(wake_fd_, fds, -1)) break;
    if (fds[1].revents & (POLLHUP | POLLERR | POLLNVAL)) {
      // No peer on the line (a pty whose other end is closed): wait instead of spinning.
      std::vector<pollfd> wake_only(1);
      if (!wait_readable(wake_fd_, wake_only, 100)) break;
      continue;
    }
    if (!(fds[1].revents & POLLIN)) continue;
    const int rc = modbus_receive(ctx.get(), frame);
    if (rc > 0) {
      handle(ctx.get(), frame, rc, true);
    } else if (rc < 0) {
      modbus_flush(ctx.get());  // bad CRC or a torn frame: resynchronise on the next one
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
