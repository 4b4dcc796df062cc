// The Modbus server with a real libmodbus client on loopback: the map over TCP, the
// exceptions a PLC gets, several clients at once, and RTU over a socat pty pair.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <thread>
#include <vector>

#include "io/modbus/pdu.hpp"
#include "tests/io/modbus_test_rig.hpp"

extern char** environ;

namespace {

using servopneu::test::Client;
using servopneu::test::ModbusRig;
using namespace servopneu::fw::unit;

std::uint16_t param_addr(const char* name) {
  for (std::size_t k = 0; k < kParameterCount<float>; ++k) {
    if (std::string(kParameterTable<float>[k].name) == name) {
      return kParameterTable<float>[k].address;
    }
  }
  ADD_FAILURE() << name;
  return 0;
}

std::uint16_t read_statusword(modbus_t* c) {
  std::uint16_t sw_reg = 0;
  EXPECT_EQ(modbus_read_input_registers(c, 0, 1, &sw_reg), 1) << modbus_strerror(errno);
  return sw_reg;
}

// Polls the statusword until (sw & mask) == value or 2 s pass.
bool wait_status(modbus_t* c, std::uint16_t mask, std::uint16_t value) {
  for (int i = 0; i < 400; ++i) {
    if ((read_statusword(c) & mask) == value) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

int write_cw(modbus_t* c, std::uint16_t cw) {
  return modbus_write_register(c, 0, cw);
}

TEST(ModbusServer, EnableAndMoveOverTcp) {
  ModbusRig rig;
  std::string error;
  ASSERT_TRUE(rig.start(&error)) << error;
  ASSERT_GT(rig.port(), 0);
  Client c(rig.connect_client());
  ASSERT_TRUE(c) << modbus_strerror(errno);
  ASSERT_TRUE(wait_status(c.get(), 0x4F, 0x40));
  // The PID on the bench plant (see tests/firmware/unit_test_bench.hpp), chosen over Modbus.
  std::uint16_t r[2];
  put_i32(r, static_cast<int>(servopneu::fw::control::LawKind::pid));
  ASSERT_EQ(modbus_write_registers(c.get(), param_addr("law_kind"), 2, r), 2);
  for (const auto& row : servopneu::test::kBenchPid) {
    put_f32(r, row.value);
    ASSERT_EQ(modbus_write_registers(c.get(), param_addr(row.name), 2, r), 2) << row.name;
  }
  ASSERT_EQ(write_cw(c.get(), 0x06), 1);
  ASSERT_TRUE(wait_status(c.get(), 0x6F, 0x21));
  ASSERT_EQ(write_cw(c.get(), 0x07), 1);
  ASSERT_TRUE(wait_status(c.get(), 0x6F, 0x23));
  ASSERT_EQ(write_cw(c.get(), 0x0F), 1);
  ASSERT_TRUE(wait_status(c.get(), 0x6F, 0x27));
  put_i32(r, 130'000'000);
  ASSERT_EQ(modbus_write_registers(c.get(), 2, 2, r), 2);
  ASSERT_EQ(write_cw(c.get(), 0x1F), 1);
  ASSERT_TRUE(wait_status(c.get(), sw::set_point_acknowledge, sw::set_point_acknowledge));
  ASSERT_EQ(write_cw(c.get(), 0x0F), 1);
  ASSERT_TRUE(wait_status(c.get(), sw::set_point_acknowledge, 0));
  ASSERT_TRUE(wait_status(c.get(), sw::target_reached, sw::target_reached));
  std::uint16_t in[14];
  ASSERT_EQ(modbus_read_input_registers(c.get(), 0, 14, in), 14);
  EXPECT_NEAR(get_i32(in + 2), 130'000'000, 30'000);
  EXPECT_GT(get_u32(in + 12), 100u);  // cycle counter runs
  // Parameters refused while enabled, with exception 03.
  put_f32(r, 1.0f);
  EXPECT_EQ(modbus_write_registers(c.get(), param_addr("pid.kp"), 2, r), -1);
  EXPECT_EQ(errno, EMBXILVAL);
}

TEST(ModbusServer, IllegalAddressesValuesAndFunctions) {
  ModbusRig rig;
  ASSERT_TRUE(rig.start());
  Client c(rig.connect_client());
  ASSERT_TRUE(c);
  std::uint16_t r[130];
  EXPECT_EQ(modbus_read_registers(c.get(), 18, 1, r), -1);
  EXPECT_EQ(errno, EMBXILADD);
  EXPECT_EQ(modbus_read_input_registers(c.get(), 50, 2, r), -1);
  EXPECT_EQ(errno, EMBXILADD);
  EXPECT_EQ(modbus_write_register(c.get(), 1, 7), -1);  // mode 7 unsupported
  EXPECT_EQ(errno, EMBXILVAL);
  // Unsupported function codes: coils, discrete inputs.
  std::uint8_t bits[8];
  EXPECT_EQ(modbus_read_bits(c.get(), 0, 1, bits), -1);
  EXPECT_EQ(errno, EMBXILFUN);
  EXPECT_EQ(modbus_write_bit(c.get(), 0, 1), -1);
  EXPECT_EQ(errno, EMBXILFUN);
  // A raw request with a quantity of 0 (libmodbus's client would refuse to send it).
  const std::uint8_t raw[] = {0x01, 0x03, 0x00, 0x00, 0x00, 0x00};
  ASSERT_GT(modbus_send_raw_request(c.get(), raw, sizeof raw), 0);
  std::uint8_t rsp[MODBUS_TCP_MAX_ADU_LENGTH];
  ASSERT_EQ(modbus_receive_confirmation(c.get(), rsp), 9);  // MBAP + exception PDU
  EXPECT_EQ(rsp[7], 0x83);
  EXPECT_EQ(rsp[8], 0x03);
  // The connection is still good afterwards.
  EXPECT_EQ(modbus_read_registers(c.get(), 0, 17, r), 17);
  EXPECT_GE(rig.server().stats().exceptions, 6u);
}

TEST(ModbusServer, SeveralClientsAtOnce) {
  ModbusRig rig;
  ASSERT_TRUE(rig.start());
  constexpr int kClients = 4;
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < kClients; ++i) {
    threads.emplace_back([&rig, &ok, i] {
      Client c(rig.connect_client());
      if (!c) return;
      for (int k = 0; k < 40; ++k) {
        std::uint16_t r[2];
        // Each client writes its own value to the target and reads the cycle counter.
        put_i32(r, 1000 * i + k);
        if (modbus_write_registers(c.get(), 2, 2, r) != 2) return;
        if (modbus_read_input_registers(c.get(), 12, 2, r) != 2) return;
      }
      ok += 1;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), kClients);
  EXPECT_EQ(rig.server().stats().tcp_connections, static_cast<std::uint64_t>(kClients));
}

TEST(ModbusServer, GarbageFromOneClientDoesNotDisturbAnother) {
  ModbusRig rig;
  ASSERT_TRUE(rig.start());
  Client good(rig.connect_client());
  ASSERT_TRUE(good);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(rig.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  const std::uint8_t junk[] = {0xde, 0xad, 0xbe, 0xef, 0x00, 0x02, 0x01, 0x10, 0xff, 0xff};
  ASSERT_EQ(::write(fd, junk, sizeof junk), static_cast<ssize_t>(sizeof junk));
  std::uint16_t r[17];
  EXPECT_EQ(modbus_read_registers(good.get(), 0, 17, r), 17);
  ::close(fd);
  EXPECT_EQ(modbus_read_registers(good.get(), 0, 17, r), 17);
}

TEST(ModbusServer, TooManyClientsAreTurnedAway) {
  servopneu::io::modbus::ModbusServerOptions o;
  o.max_tcp_clients = 2;
  ModbusRig rig(o);
  ASSERT_TRUE(rig.start());
  Client a(rig.connect_client()), b(rig.connect_client());
  ASSERT_TRUE(a && b);
  std::uint16_t r[1];
  ASSERT_EQ(modbus_read_registers(a.get(), 0, 1, r), 1);
  ASSERT_EQ(modbus_read_registers(b.get(), 0, 1, r), 1);
  // From an address with no connection yet (one from 127.0.0.1 would replace a or b:
  // modbus_connection_limits_test.cpp).
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in local{};
  local.sin_family = AF_INET;
  local.sin_addr.s_addr = htonl(0x7f000002);  // 127.0.0.2
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&local), sizeof local), 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(rig.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) {
    Client extra(modbus_new_tcp("127.0.0.1", rig.port()));
    modbus_set_socket(extra.get(), fd);
    modbus_set_response_timeout(extra.get(), 1, 0);
    EXPECT_EQ(modbus_read_registers(extra.get(), 0, 1, r), -1);
  } else {
    ::close(fd);
  }
  EXPECT_EQ(modbus_read_registers(a.get(), 0, 1, r), 1);
  EXPECT_EQ(modbus_read_registers(b.get(), 0, 1, r), 1);
}

TEST(ModbusServer, WithoutTicksRequestsGetServerBusyAndAreNotApplied) {
  ModbusRig rig({}, nullptr, /*tick=*/false);
  ASSERT_TRUE(rig.start());
  Client c(rig.connect_client());
  ASSERT_TRUE(c);
  EXPECT_EQ(modbus_write_register(c.get(), 16, 1234), -1);
  EXPECT_EQ(errno, EMBXSBUSY);
  rig.start_ticking();
  std::uint16_t r = 0;
  ASSERT_EQ(modbus_read_registers(c.get(), 16, 1, &r), 1);
  EXPECT_EQ(r, 0);  // the timed-out write was withdrawn, never applied
}

TEST(ModbusServer, PortInUseIsReported) {
  ModbusRig first;
  ASSERT_TRUE(first.start());
  servopneu::io::modbus::ModbusServerOptions o;
  o.tcp_port = first.port();
  servopneu::io::modbus::RegisterMailbox mailbox;
  servopneu::io::modbus::ModbusServer second(mailbox, o);
  std::string error;
  EXPECT_FALSE(second.start(&error));
  EXPECT_NE(error.find("listen"), std::string::npos) << error;
}

// RTU over a pty pair made by socat: the server on one end, a libmodbus RTU client on the
// other.
class SocatPair {
 public:
  SocatPair() {
    const auto dir =
        std::filesystem::temp_directory_path() / ("servopneu-rtu-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    a_ = (dir / "a").string();
    b_ = (dir / "b").string();
    const std::string pa = "pty,raw,echo=0,link=" + a_;
    const std::string pb = "pty,raw,echo=0,link=" + b_;
    const char* argv[] = {"socat", pa.c_str(), pb.c_str(), nullptr};
    if (posix_spawnp(&pid_, "socat", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      pid_ = -1;
      return;
    }
    for (int i = 0; i < 200 && !(std::filesystem::exists(a_) && std::filesystem::exists(b_)); ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  ~SocatPair() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  bool ok() const { return pid_ > 0 && std::filesystem::exists(a_); }
  const std::string& a() const { return a_; }
  const std::string& b() const { return b_; }

 private:
  pid_t pid_ = -1;
  std::string a_, b_;
};

TEST(ModbusServer, RtuOverAPtyPair) {
  SocatPair pty;
  if (!pty.ok()) GTEST_SKIP() << "socat not available";
  servopneu::io::modbus::ModbusServerOptions o;
  o.tcp_enabled = false;
  o.rtu_device = pty.a();
  o.rtu_baud = 115200;
  o.unit_id = 7;
  ModbusRig rig(o);
  std::string error;
  ASSERT_TRUE(rig.start(&error)) << error;
  Client c(modbus_new_rtu(pty.b().c_str(), 115200, 'N', 8, 1));
  ASSERT_TRUE(c);
  modbus_set_slave(c.get(), 7);
  modbus_set_response_timeout(c.get(), 1, 0);
  ASSERT_EQ(modbus_connect(c.get()), 0) << modbus_strerror(errno);
  std::uint16_t r[17];
  ASSERT_EQ(modbus_read_registers(c.get(), 0, 17, r), 17) << modbus_strerror(errno);
  EXPECT_EQ(r[1], 1);
  ASSERT_EQ(modbus_write_register(c.get(), 16, 250), 1);
  EXPECT_EQ(rig.with_unit([](auto& unit, auto&) { return unit.plc().watchdog_ms; }), 250);
  EXPECT_EQ(modbus_read_registers(c.get(), 20, 1, r), -1);
  EXPECT_EQ(errno, EMBXILADD);
  // Another unit id on the line gets no answer, and costs ours nothing: with unit 8
  // absent the master's next request, after its response timeout, is answered at once.
  modbus_set_slave(c.get(), 8);
  modbus_set_response_timeout(c.get(), 0, 200'000);
  EXPECT_EQ(modbus_read_registers(c.get(), 0, 1, r), -1);
  modbus_set_slave(c.get(), 7);
  modbus_set_response_timeout(c.get(), 1, 0);
  std::uint16_t sw_reg = 0;
  ASSERT_EQ(modbus_read_input_registers(c.get(), 0, 1, &sw_reg), 1) << modbus_strerror(errno);
  EXPECT_EQ(sw_reg & 0x4F, 0x40);
  // With unit 8 present its reply follows its request on the line: skipped, not taken
  // for a request, and our next request is answered.
  const int line = modbus_get_socket(c.get());
  const auto send_raw = [line](std::vector<std::uint8_t> frame) {
    std::uint16_t crc = 0xFFFF;
    for (const std::uint8_t byte : frame) {
      crc ^= byte;
      for (int bit = 0; bit < 8; ++bit) crc = (crc & 1) ? (crc >> 1) ^ 0xA001 : crc >> 1;
    }
    frame.push_back(static_cast<std::uint8_t>(crc & 0xFF));
    frame.push_back(static_cast<std::uint8_t>(crc >> 8));
    return ::write(line, frame.data(), frame.size()) == static_cast<ssize_t>(frame.size());
  };
  ASSERT_TRUE(send_raw({8, 0x03, 0x00, 0x00, 0x00, 0x01}));  // the master asks unit 8
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(send_raw({8, 0x03, 0x02, 0x12, 0x34}));  // unit 8 answers
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_EQ(modbus_read_input_registers(c.get(), 0, 1, &sw_reg), 1) << modbus_strerror(errno);
  EXPECT_EQ(sw_reg & 0x4F, 0x40);
}

}  // namespace
