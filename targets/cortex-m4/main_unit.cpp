// The unit image: PositioningUnit<float> on the STM32F405, its register map served by the
// Modbus RTU slave on USART1 (19200 baud, 8N2, slave address 1), the parameter store in
// .noinit RAM (ram_parameter_store.hpp), and the lockstep sensor link to a twin on USART2
// (firmware/link/twin_link.hpp): each 'S' frame is one tick's readings, answered by the
// tick's valve output. Everything is polled from one loop; the tick runs when its readings
// have arrived, Modbus frames and holding-100 commands are served between ticks.
// At 'E' it reports its figures (stack high-water, SysTick cycles per tick and per served
// frame) on the link and through semihosting, and ends the emulation.
#include <cstddef>
#include <cstdint>

#include "firmware/link/modbus_rtu_slave.hpp"
#include "firmware/link/twin_link.hpp"
#include "targets/cortex-m4/lockstep_hal.hpp"
#include "targets/cortex-m4/ram_parameter_store.hpp"
#include "targets/cortex-m4/semihosting.hpp"
#include "targets/cortex-m4/stm32f405_usart.hpp"
#include "targets/cortex-m4/systick_clock.hpp"
#include "targets/cortex-m4/unit_image.hpp"

namespace servopneu::target {
std::uint32_t stack_high_water_bytes();  // startup.cpp
}

namespace {

namespace twin = servopneu::fw::link::twin;
using servopneu::target::ImageUnit;

constexpr std::uint32_t kRtuBaud = 19200;
constexpr std::uint8_t kSlaveAddress = 1;
// The line the slave times its silences for (t1.5, t3.5). On a board, the line's own baud
// rate. qemu hands a pty's bytes to the UART one per round of its main loop, not at a line
// rate, with gaps of a millisecond and more under load: the qemu tests build the image
// with -DRTU_TIMING_BAUD=1200 (t1.5 13.75 ms, t3.5 32.1 ms), so that those gaps do not
// split frames (the host tests check the 19200-baud timing itself).
#ifndef RTU_TIMING_BAUD
#define RTU_TIMING_BAUD kRtuBaud
#endif

using Store = servopneu::target::RamParameterStore<ImageUnit::kBlobSize>;
__attribute__((section(".noinit"))) Store::Record g_store_record;

// Static, not on the stack: the unit and the link buffers are the image's RAM figure.
ImageUnit g_unit;
servopneu::target::LockstepHal g_hal;
servopneu::fw::link::ModbusRtuSlave<ImageUnit> g_slave({kSlaveAddress, RTU_TIMING_BAUD, 11});
twin::Receiver g_link_rx;
// The largest frame the image sends is the tick's reply.
std::uint8_t g_link_tx[twin::kActuatorsBody + 4];
static_assert(twin::kFiguresBody <= twin::kActuatorsBody);
static_assert(ImageUnit::kBlobSize + 2 <= twin::kMaxBody, "the parameter blob outgrew the link");

// "# name value ..." through semihosting, for the log of the run.
void report(const twin::Figures& f) {
  char line[256];
  char* p = line;
  auto field = [&p](const char* name, std::uint32_t v) {
    while (*name != '\0') *p++ = *name++;
    servopneu::target::put_decimal(p, v);
  };
  field("# ticks ", f.ticks);
  field(" stack_high_water_bytes ", f.stack_high_water_bytes);
  field(" tick_cycles_max ", f.tick_cycles_max);
  field(" tick_cycles_mean ", f.tick_cycles_mean);
  field(" serve_cycles_max ", f.serve_cycles_max);
  field(" frames_served ", f.frames_served);
  field(" crc_errors ", f.crc_errors);
  field(" gap_errors ", f.gap_errors);
  field(" overruns ", f.overruns);
  *p++ = '\n';
  *p = '\0';
  servopneu::target::semihost_write0(line);
}

}  // namespace

int firmware_main() {
  using servopneu::target::Usart;
  servopneu::target::SysTickClock clock;
  const Usart plc_uart(servopneu::target::kUsart1, kRtuBaud, true);
  const Usart twin_uart(servopneu::target::kUsart2, 115200, false);
  Store store(g_store_record);
  g_unit.load_parameters(store);  // nothing stored keeps the defaults

  std::uint64_t tick_cycles_sum = 0;
  twin::Figures figures;
  for (;;) {
    const std::uint32_t now_us = clock.now_us();
    if (plc_uart.readable()) g_slave.on_byte(plc_uart.read(), now_us);
    const std::uint64_t serve_start = clock.now_cycles();
    if (const std::size_t n = g_slave.poll(g_unit, now_us)) {
      const auto cycles = static_cast<std::uint32_t>(clock.now_cycles() - serve_start);
      if (cycles > figures.serve_cycles_max) figures.serve_cycles_max = cycles;
      plc_uart.write(g_slave.reply(), n);
    }
    servopneu::target::persistence(g_unit, store);

    if (!twin_uart.readable() || !g_link_rx.on_byte(twin_uart.read())) continue;
    switch (g_link_rx.type()) {
      case twin::kSensors: {
        g_hal.set(twin::decode_sensors(g_link_rx.body()));
        const servopneu::fw::unit::PlcObjects plc_used = g_unit.plc();
        const std::uint64_t start = clock.now_cycles();
        g_unit.tick(g_hal);
        const auto cycles = static_cast<std::uint32_t>(clock.now_cycles() - start);
        if (cycles > figures.tick_cycles_max) figures.tick_cycles_max = cycles;
        tick_cycles_sum += cycles;
        ++figures.ticks;
        std::uint8_t body[twin::kActuatorsBody];
        twin::encode(servopneu::target::actuators_of(g_unit, g_hal, plc_used), body);
        twin_uart.write(g_link_tx, twin::frame(twin::kActuators, body, sizeof body, g_link_tx));
        break;
      }
      case twin::kParameters: {
        const std::uint8_t* body = g_link_rx.body();
        const std::uint8_t ok = g_unit.load_parameter_blob(body + 2, g_link_rx.size() - 2) ? 1 : 0;
        twin_uart.write(g_link_tx, twin::frame(twin::kParametersDone, &ok, 1, g_link_tx));
        break;
      }
      case twin::kEnd: {
        const auto counters = g_slave.counters();
        figures.stack_high_water_bytes = servopneu::target::stack_high_water_bytes();
        figures.tick_cycles_mean =
            figures.ticks == 0 ? 0 : static_cast<std::uint32_t>(tick_cycles_sum / figures.ticks);
        figures.frames_served = counters.served;
        figures.crc_errors = counters.crc_errors;
        figures.gap_errors = counters.gap_errors;
        figures.overruns = counters.overruns;
        std::uint8_t body[twin::kFiguresBody];
        twin::encode(figures, body);
        twin_uart.write(g_link_tx, twin::frame(twin::kEndFigures, body, sizeof body, g_link_tx));
        report(figures);
        return 0;
      }
      default:
        break;  // frames the board sends are not for it
    }
  }
}
