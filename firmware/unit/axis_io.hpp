#pragma once
// The unit's sensor and valve I/O through the drivers (firmware/drivers/): position from
// the quadrature counter or the SSI reader, chamber pressures from the ADC codes, and the
// valve command to the DAC or, as pulses, to the four on/off valves. Position arithmetic
// stays in integers (1/32 nm) up to the final conversion, so the offset and every count are
// exact whatever Real is.
#include <cstdint>

#include "firmware/drivers/onoff_modulator.hpp"
#include "firmware/drivers/pressure_adc.hpp"
#include "firmware/drivers/ssi_reader.hpp"
#include "firmware/drivers/valve_dac.hpp"
#include "firmware/hal.hpp"
#include "firmware/unit/supervision/monitors.hpp"
#include "firmware/unit/unit_config.hpp"

namespace servopneu::fw::unit {

// Sensor resolution in 1/32 nm per count (hal.hpp, docs/twin.md "Sensors"):
// 10 um, 1 um, and 4 um / 1024 = 3.90625 nm = 125/32 nm.
constexpr std::int64_t resolution_nm_x32(PositionSensorKind kind) {
  switch (kind) {
    case PositionSensorKind::incremental:
      return 10'000 * 32;
    case PositionSensorKind::absolute_ssi:
      return 1'000 * 32;
    case PositionSensorKind::fine_incremental:
      return 125;
  }
  return 0;
}

template <typename Real = float>
struct AxisReading {
  bool position_valid = false;  // false only before the first good SSI frame
  Real position_m = 0;
  PositionSensorMonitor::Sample monitor{};
  bool has_pressures = false;
  Real pa_pa = 0;
  Real pb_pa = 0;
};

template <typename Real = float>
class AxisIo {
 public:
  void configure(const drivers::ValveDacConfig<Real>& valve, const drivers::SsiConfig& ssi) {
    dac_.configure(valve);
    ssi_.configure(ssi);
    ssi_.reset();
  }

  AxisReading<Real> read(Hal& hal, const UnitConfig<Real>& cfg) {
    AxisReading<Real> r;
    std::int32_t count = 0;
    if (cfg.sensor == PositionSensorKind::absolute_ssi) {
      const drivers::SsiReading frame = ssi_.read(hal);
      r.monitor.frame_ok = frame.status == drivers::SsiStatus::ok;
      r.position_valid = ssi_.has_position();
      count = frame.count;
    } else {
      count = hal.quadrature_count();
      r.monitor.illegal_transitions = hal.quadrature_illegal_transitions();
      r.position_valid = true;
    }
    r.monitor.reading = count;
    const std::int64_t x32 = std::int64_t{count} * resolution_nm_x32(cfg.sensor) +
                             std::int64_t{cfg.position_offset_nm} * 32;
    r.position_m = static_cast<Real>(x32) * Real(1e-9 / 32.0);
    std::uint16_t code_a = 0;
    std::uint16_t code_b = 0;
    if (hal.read_pressure_adc(code_a, code_b) && drivers::PressureAdc<Real>::valid(code_a) &&
        drivers::PressureAdc<Real>::valid(code_b)) {
      r.has_pressures = true;
      r.pa_pa = drivers::PressureAdc<Real>::to_pa(code_a);
      r.pb_pa = drivers::PressureAdc<Real>::to_pa(code_b);
    }
    return r;
  }

  void configure_actuator(const drivers::OnOffModulatorConfig<Real>& onoff,
                          std::uint32_t cycle_us) {
    onoff_.configure(onoff, cycle_us);
  }

  std::uint16_t write_valve(Hal& hal, Real u) {
    const std::uint16_t code = dac_.to_code(u);
    hal.write_valve_dac(code);
    return code;
  }

  // The command as on/off valve pulses; `restart` begins a new PWM period at once (the safe
  // state must not wait for the end of a pulse). The slow mode's choice sees the pressures.
  std::uint8_t write_onoff(Hal& hal, Real u, bool restart, const AxisReading<Real>& r,
                           Real supply_pa, Real atmospheric_pa) {
    if (restart) onoff_.reset();
    const drivers::OnOffPressures<Real> p{r.has_pressures, r.pa_pa, r.pb_pa, supply_pa,
                                          atmospheric_pa};
    const std::uint8_t mask = onoff_.update(u, p);
    hal.write_onoff_valves(mask);
    return mask;
  }

  // What the DAC actually puts out, in mV around the valve's nominal closed centre (5 V),
  // not around the calibrated null: input 11 must show a miscalibrated null as the
  // offset it is, whatever the command was.
  static std::int16_t valve_millivolts(std::uint16_t code) {
    using Dac = drivers::ValveDac<Real>;
    const Real mv = (Dac::code_to_volts(code) - Dac::kFullScaleV / Real(2)) * Real(1000);
    const Real clamped = mv > Real(32767) ? Real(32767) : (mv < Real(-32768) ? Real(-32768) : mv);
    return static_cast<std::int16_t>(clamped >= 0 ? clamped + Real(0.5) : clamped - Real(0.5));
  }

 private:
  drivers::ValveDac<Real> dac_{};
  drivers::OnOffModulator<Real> onoff_{};
  drivers::SsiReader ssi_{};
};

}  // namespace servopneu::fw::unit
