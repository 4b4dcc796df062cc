// The twin's end of the lockstep sensor link to the unit image under qemu
// (firmware/link/twin_link.hpp, the image's USART2 as a Unix socket of qemu's): every
// control period the physics twin's sensors (sim/twin_hal.hpp) go to the image, the
// image's valve command comes back and drives the twin, as LoopStep does for the host's
// own unit (the computation delay included). The PLC talks to the image meanwhile over
// Modbus RTU on its other UART; this program does not.
//
// Beside the image runs the host build of the same unit (PositioningUnit<float>, the same
// parameters, sent to the image as a blob first), fed the same readings and the PLC
// objects the image's tick ran with; every tick's DAC code, statusword and valve command
// of the two are compared and written to the trace.
//
//   rtu_twin_bridge SOCKET TRACE.csv STOP_FILE [MAX_TICKS [PAUSE_US [scenario overrides...]]]
// Runs until STOP_FILE exists (or MAX_TICKS, default 200000), pausing PAUSE_US of wall
// clock after each tick (default 0: leaves qemu time to pass the PLC's bytes on, since
// it hands every UART byte over in a main-loop round of its own), then asks the image for its
// figures and prints one JSON summary line. Exit 0 when the link worked (the caller judges
// the figures), 1 on a link failure.
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "firmware/link/twin_link.hpp"
#include "firmware/unit/plc/plc_holding.hpp"
#include "plant/axis_model.hpp"
#include "sim/scenario.hpp"
#include "sim/twin_hal.hpp"
#include "sim/unit_setup.hpp"
#include "targets/cortex-m4/lockstep_hal.hpp"

namespace {

namespace twin = servopneu::fw::link::twin;
using servopneu::sim::SimUnit;

class Link {
 public:
  explicit Link(const std::string& path) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (;;) {
      fd_ = ::socket(AF_UNIX, SOCK_STREAM, 0);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
      if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return;
      ::close(fd_);
      if (std::chrono::steady_clock::now() > deadline)
        throw std::runtime_error("cannot connect to the image's sensor link at " + path);
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  ~Link() { ::close(fd_); }

  void send(std::uint8_t type, const std::uint8_t* body, std::size_t size) {
    if (size > twin::kMaxBody) throw std::runtime_error("sensor link: frame too large");
    const std::size_t n = twin::frame(type, body, size, out_.data());
    for (std::size_t done = 0; done < n;) {
      const ssize_t w = ::write(fd_, out_.data() + done, n - done);
      if (w <= 0) throw std::runtime_error("sensor link: write failed");
      done += static_cast<std::size_t>(w);
    }
  }
  // Waits for a frame of `type` (others are a protocol error).
  const std::uint8_t* receive(std::uint8_t type) {
    for (;;) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20'000) <= 0)
        throw std::runtime_error("sensor link: no reply from the image within 20 s");
      std::uint8_t buf[256];
      const ssize_t r = ::read(fd_, buf, sizeof buf);
      if (r <= 0) throw std::runtime_error("sensor link: the image closed the link");
      for (ssize_t i = 0; i < r; ++i) {
        if (!rx_.on_byte(buf[i])) continue;
        if (i + 1 != r) throw std::runtime_error("sensor link: bytes after a reply");
        if (rx_.type() != type)
          throw std::runtime_error(std::string("sensor link: expected frame '") +
                                   static_cast<char>(type) + "', got '" +
                                   static_cast<char>(rx_.type()) + "'");
        return rx_.body();
      }
    }
  }
  std::uint32_t errors() const { return rx_.errors(); }

 private:
  int fd_ = -1;
  std::array<std::uint8_t, twin::kMaxBody + 4> out_{};
  twin::Receiver rx_;
};

twin::Sensors read_sensors(servopneu::sim::TwinHal& hal) {
  twin::Sensors s;
  s.time_us = hal.micros();
  s.quadrature_count = hal.quadrature_count();
  s.quadrature_illegal = hal.quadrature_illegal_transitions();
  s.ssi_ok = hal.ssi_read_frame(s.ssi_raw);
  s.has_pressures = hal.read_pressure_adc(s.pa_code, s.pb_code);
  return s;
}

int run(int argc, char** argv) {
  if (argc < 4) {
    std::cerr << "usage: rtu_twin_bridge SOCKET TRACE.csv STOP_FILE [MAX_TICKS [PAUSE_US "
                 "[overrides...]]]\n";
    return 2;
  }
  const std::string socket_path = argv[1];
  const std::string stop_file = argv[3];
  const long max_ticks = argc > 4 ? std::stol(argv[4]) : 200000;
  const long pause_us = argc > 5 ? std::stol(argv[5]) : 0;
  const std::vector<std::string> overrides(argv + std::min(argc, 6), argv + argc);
  const auto scenario = servopneu::sim::default_closed_loop_scenario(overrides);

  servopneu::plant::AxisModel axis(scenario.axis);
  axis.reset_at_rest(scenario.demand.from_m);
  servopneu::sim::TwinHal twin_hal(scenario.axis);
  twin_hal.power_up(axis);
  SimUnit host;
  servopneu::sim::configure_unit(scenario, host);
  servopneu::target::LockstepHal host_hal;

  Link link(socket_path);
  {
    std::vector<std::uint8_t> body(2 + SimUnit::kBlobSize);
    const std::size_t n = host.save_parameter_blob(body.data() + 2, SimUnit::kBlobSize);
    body[0] = static_cast<std::uint8_t>(n);
    body[1] = static_cast<std::uint8_t>(n >> 8);
    link.send(twin::kParameters, body.data(), n + 2);
    if (link.receive(twin::kParametersDone)[0] != 1)
      throw std::runtime_error("the image refused the host unit's parameter blob");
  }

  std::ofstream trace(argv[2]);
  trace << "tick,time_s,x_m,statusword,host_statusword,u,host_u,dac,host_dac\n";
  const double period_s = scenario.run.period_s;
  const double delay_s = std::min(scenario.controller.computation_delay_s, period_s);
  auto previous = twin_hal.actuator_command();
  long ticks = 0, dac_equal = 0, statusword_equal = 0, u_bit_equal = 0;
  double max_du = 0;
  std::uint16_t last_statusword = 0;
  // Ticks with target reached (bit 10) after a set-point was acknowledged (bit 12) and
  // released: the move's arrival as the image reports it.
  bool acknowledged = false;
  long reached_ticks = 0;
  const auto wall_start = std::chrono::steady_clock::now();
  for (; ticks < max_ticks; ++ticks) {
    if (ticks % 50 == 0 && std::filesystem::exists(stop_file)) break;
    const twin::Sensors s = read_sensors(twin_hal);
    std::uint8_t body[twin::kSensorsBody];
    twin::encode(s, body);
    link.send(twin::kSensors, body, sizeof body);
    const twin::Actuators a = twin::decode_actuators(link.receive(twin::kActuators));

    // The host's copy: the same readings, the PLC objects the image's tick ran with.
    servopneu::fw::unit::PlcObjects plc = host.plc();
    if (!servopneu::fw::unit::detail::decode_plc(a.plc, plc)) {
      std::string regs;
      for (std::uint16_t r : a.plc) regs += " " + std::to_string(r);
      throw std::runtime_error("tick " + std::to_string(ticks) +
                               ": the image reported PLC objects out of range:" + regs);
    }
    host.set_plc(plc);
    host_hal.set(s);
    host.tick(host_hal);
    const float u = std::bit_cast<float>(a.u_bits);
    const float host_u = host.snapshot().u;
    dac_equal += a.dac_code == host_hal.dac_code() ? 1 : 0;
    statusword_equal += a.statusword == host.snapshot().statusword ? 1 : 0;
    u_bit_equal += a.u_bits == std::bit_cast<std::uint32_t>(host_u) ? 1 : 0;
    max_du = std::max(max_du, static_cast<double>(std::fabs(u - host_u)));
    last_statusword = a.statusword;
    if ((a.statusword & (1u << 12)) != 0) acknowledged = true;
    if (acknowledged && (a.statusword & (1u << 12)) == 0 && (a.statusword & (1u << 10)) != 0)
      ++reached_ticks;
    trace << ticks << ',' << s.time_us * 1e-6 << ',' << axis.state().x_m << ',' << a.statusword
          << ',' << host.snapshot().statusword << ',' << u << ',' << host_u << ',' << a.dac_code
          << ',' << host_hal.dac_code() << '\n';

    // The twin moves on the image's command (sim/loop_step.cpp: the previous command is
    // held for the computation delay).
    twin_hal.write_valve_dac(a.dac_code);
    const auto command = twin_hal.actuator_command();
    if (delay_s > 0) {
      axis.advance(delay_s, previous);
      twin_hal.observe(axis);
    }
    axis.advance(period_s - delay_s, command);
    twin_hal.observe(axis);
    previous = command;
    if (pause_us > 0) std::this_thread::sleep_for(std::chrono::microseconds(pause_us));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  link.send(twin::kEnd, nullptr, 0);
  const twin::Figures f = twin::decode_figures(link.receive(twin::kEndFigures));
  const nlohmann::json summary = {
      {"ticks", ticks},
      {"wall_s", wall_s},
      {"dac_equal", dac_equal},
      {"statusword_equal", statusword_equal},
      {"u_bit_identical", u_bit_equal},
      {"max_abs_du", max_du},
      {"final_statusword", last_statusword},
      {"target_reached_ticks", reached_ticks},
      {"final_position_m", axis.state().x_m},
      {"link_errors", link.errors()},
      {"image",
       {{"ticks", f.ticks},
        {"stack_high_water_bytes", f.stack_high_water_bytes},
        {"tick_cycles_max", f.tick_cycles_max},
        {"tick_cycles_mean", f.tick_cycles_mean},
        {"serve_cycles_max", f.serve_cycles_max},
        {"frames_served", f.frames_served},
        {"crc_errors", f.crc_errors},
        {"gap_errors", f.gap_errors},
        {"overruns", f.overruns}}},
  };
  std::cout << summary.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "rtu_twin_bridge: " << e.what() << "\n";
    return 1;
  }
}
