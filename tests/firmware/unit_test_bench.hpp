#pragma once
// A test bench for the positioning unit without the physics twin: a fake Hal backed by a
// tiny plant (valve command -> velocity, first order; position integrates it), sensors made
// from the plant position as the drivers expect them, and helpers to talk to the unit
// through the register map as a PLC would. Shared by tests/firmware and tests/io.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <vector>

#include "firmware/control/pid.hpp"
#include "firmware/drivers/gray_code.hpp"
#include "firmware/drivers/pressure_adc.hpp"
#include "firmware/drivers/valve_dac.hpp"
#include "firmware/hal.hpp"
#include "firmware/unit/plc/register_map.hpp"
#include "firmware/unit/positioning_unit.hpp"

namespace servopneu::test {

namespace fw = servopneu::fw;

// Plant: dv/dt = (k u - v) / tau, dx/dt = v, with a stuck mode (piston blocked) and sensor
// faults to inject. A stand-in for the unit's logic tests, not a model of the axis.
class FakeAxis final : public fw::Hal {
 public:
  double x_m = 0.100;
  double v_m_s = 0;
  double gain_m_s = 0.75;
  double tau_s = 0.010;
  bool stuck = false;
  std::uint32_t now_us = 0;
  std::uint32_t period_us = 2000;
  // Sensor and supply faults.
  bool freeze_count = false;
  std::int32_t frozen_count = 0;
  std::uint32_t illegal_transitions = 0;
  bool ssi_dead = false;
  bool pressures = false;
  double pa_pa = 4e5;
  double pb_pa = 4e5;
  std::uint16_t last_code = 0;
  int dac_writes = 0;

  std::uint32_t micros() const override { return now_us; }
  std::int32_t quadrature_count() const override {
    return freeze_count ? frozen_count : static_cast<std::int32_t>(std::floor(x_m / 10e-6));
  }
  std::uint32_t quadrature_illegal_transitions() const override { return illegal_transitions; }
  bool ssi_read_frame(std::uint32_t& raw) override {
    if (ssi_dead) return false;
    const auto count = static_cast<std::uint32_t>(std::lround(x_m / 1e-6));
    raw = fw::drivers::binary_to_gray(count) << 1;
    return true;
  }
  bool read_pressure_adc(std::uint16_t& a, std::uint16_t& b) override {
    if (!pressures) return false;
    a = fw::drivers::PressureAdc<double>::to_code(pa_pa);
    b = fw::drivers::PressureAdc<double>::to_code(pb_pa);
    return true;
  }
  void write_valve_dac(std::uint16_t code) override {
    last_code = code;
    ++dac_writes;
  }
  void write_onoff_valves(std::uint8_t mask) override { onoff_mask = mask; }
  std::uint8_t onoff_mask = 0;  // what the unit last wrote (the bench plant ignores it)

  double u() const { return fw::drivers::ValveDac<double>{}.to_u(last_code); }

  // Holds the last DAC code for one period (zero-order hold), like the twin.
  void advance() {
    const double dt = period_us * 1e-6;
    const int substeps = 10;
    for (int i = 0; i < substeps; ++i) {
      const double h = dt / substeps;
      v_m_s += h * (gain_m_s * u() - v_m_s) / tau_s;
      if (stuck) v_m_s = 0;
      x_m += h * v_m_s;
    }
    now_us += period_us;
  }
};

// A law that returns NaN on demand, to test the NaN guard end to end.
template <typename Real>
struct NanInjectingPid {
  fw::control::Pid<Real> pid{};
  bool inject = false;
  void reset() { pid.reset(); }
  Real update(const fw::ControlInput<Real>& in) {
    const Real u = pid.update(in);
    return inject ? std::numeric_limits<Real>::quiet_NaN() : u;
  }
};

// Gains for the bench plant (not the twin): the plant integrates u with 0.75 m/s at full
// spool, so P + D on the velocity + velocity feed-forward 1/0.75 settle without offset
// (crossover about 15 rad/s, well below the 100 rad/s velocity lag); an integrator would
// only wind up.
struct BenchRow {
  const char* name;  // parameter-table row (register map) of the same value
  float value;
};
inline constexpr BenchRow kBenchPid[] = {
    {"pid.kp", 20.0f}, {"pid.ki", 0.0f}, {"pid.kd", 0.4f}, {"pid.kff_v", 1.0f / 0.75f}};

inline void tune_for_bench(fw::control::Pid<float>& pid) {
  pid.params().gains = {kBenchPid[0].value, kBenchPid[1].value, kBenchPid[2].value};
  pid.params().shared.kff_v_s_per_m = kBenchPid[3].value;
}
inline void tune_for_bench(NanInjectingPid<float>& law) {
  tune_for_bench(law.pid);
}

template <typename Law = fw::control::Pid<float>>
struct UnitBench {
  using Unit = fw::unit::PositioningUnit<float, Law>;
  FakeAxis axis;
  Unit unit;

  UnitBench() { tune_for_bench(unit.law()); }
  virtual ~UnitBench() = default;

  // A bench that watches or constrains the axis each tick (end stops, a record of the
  // targets) overrides this; run_ms, run_until and controlword then tick through it.
  virtual void tick() {
    unit.tick(axis);
    axis.advance();
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms / 2; ++i) tick();
  }
  // Runs until pred() or the time is up; returns whether pred() came true.
  template <typename Pred>
  bool run_until(Pred pred, int max_ms) {
    for (int i = 0; i < max_ms / 2; ++i) {
      tick();
      if (pred()) return true;
    }
    return false;
  }

  fw::unit::ModbusException write(std::uint16_t addr, std::initializer_list<std::uint16_t> v) {
    const std::vector<std::uint16_t> values(v);
    return fw::unit::write_holding(unit, addr, static_cast<std::uint16_t>(values.size()),
                                   values.data());
  }
  fw::unit::ModbusException write32(std::uint16_t addr, std::int32_t value) {
    const auto u = static_cast<std::uint32_t>(value);
    return write(addr, {static_cast<std::uint16_t>(u >> 16), static_cast<std::uint16_t>(u)});
  }
  fw::unit::ModbusException controlword(std::uint16_t cw) {
    const auto e = write(0, {cw});
    tick();
    return e;
  }
  std::uint16_t statusword() const { return unit.snapshot().statusword; }
  bool status(std::uint16_t bits) const { return (statusword() & bits) == bits; }

  // 0x06, 0x07, 0x0F as a PLC does; returns whether Operation enabled (0x27) was reached.
  bool enable() {
    run_ms(10);  // power up: Not ready -> Switch on disabled
    controlword(0x06);
    controlword(0x07);
    controlword(0x0F);
    return (statusword() & 0x6F) == 0x27;
  }
  // Latch `target_nm` with the bit-4 handshake (extra controlword bits in `flags`).
  void move(std::int32_t target_nm, std::uint16_t flags = 0) {
    write32(2, target_nm);
    controlword(static_cast<std::uint16_t>(0x1F | flags));
    controlword(static_cast<std::uint16_t>(0x0F | (flags & ~0x10)));
  }
};

}  // namespace servopneu::test
