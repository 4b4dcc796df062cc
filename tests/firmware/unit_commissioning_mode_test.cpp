// The commissioning routine as a mode of the positioning unit (mode of operation -1),
// driven through the register map as a PLC drives it, on the commissioning test plant
// behind a HAL (encoder counts, pressure ADC codes, the valve DAC): the start on the rising
// edge of bit 4, the statusword bits through the phases, the abort by halt, quick stop and
// a fault, the enable refused after swapped tubing, the identified model written into the
// axis model (holding 3000-), saved and restored with the parameter blob, the product
// law's gains following it, and the CiA 402 master's commission command.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "firmware/control/smc_schedule.hpp"
#include "firmware/drivers/pressure_adc.hpp"
#include "firmware/drivers/valve_dac.hpp"
#include "firmware/hal.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/plc/cia402_master.hpp"
#include "firmware/unit/plc/register_map.hpp"
#include "firmware/unit/positioning_unit.hpp"
#include "tests/firmware/commissioning_test_plant.hpp"

namespace servopneu::test {
namespace {

namespace unit = fw::unit;
namespace cw = unit::cw;
namespace sw = unit::sw;
using fw::commissioning::CommissioningError;
using fw::commissioning::CommissioningStatus;
using unit::ErrorCode;
using unit::ModbusException;

// The test plant as the unit's peripherals deliver it: a 10 um quadrature count, the two
// pressure ADC codes when it has sensors, the valve DAC code back to a command.
class PlantHal final : public fw::Hal {
 public:
  CommissioningTestPlant plant;
  std::uint32_t now_us = 0;
  std::uint16_t code = fw::drivers::ValveDac<double>{}.to_code(0.0);

  std::uint32_t micros() const override { return now_us; }
  std::int32_t quadrature_count() const override {
    return static_cast<std::int32_t>(std::llround(plant.read().position_m / 10e-6));
  }
  std::uint32_t quadrature_illegal_transitions() const override { return 0; }
  bool ssi_read_frame(std::uint32_t&) override { return false; }
  bool read_pressure_adc(std::uint16_t& a, std::uint16_t& b) override {
    if (!plant.has_pressures) return false;
    const auto in = plant.read();
    a = fw::drivers::PressureAdc<double>::to_code(in.pa_pa);
    b = fw::drivers::PressureAdc<double>::to_code(in.pb_pa);
    return true;
  }
  void write_valve_dac(std::uint16_t c) override { code = c; }
  void write_onoff_valves(std::uint8_t) override {}

  // The spool follows the command with a first-order lag (a proportional valve's few ms),
  // and the flows saturate at spool_max: the linearized plant would otherwise accelerate
  // 0.2 kg at some 700 m/s^2 under the routine's full-command burst, beyond the 500 m/s^2
  // the unit's plausibility monitor takes for a sensor fault (the twin's valve does not).
  double spool_tau_s = 0.004;
  double spool_max = 0.4;
  double spool = 0.0;

  double u() const { return fw::drivers::ValveDac<double>{}.to_u(code); }
  void advance() {
    constexpr int kSteps = 8;
    const double h = 0.002 / kSteps;
    for (int i = 0; i < kSteps; ++i) {
      spool += (u() - spool) * h / (spool_tau_s + h);
      plant.step(std::fmax(-spool_max, std::fmin(spool_max, spool)), h);
    }
    now_us += 2000;
  }
};

constexpr std::uint16_t kStateRegister = 600;
constexpr std::uint16_t kAttained = sw::set_point_acknowledge;  // bit 12 in mode -1
constexpr std::uint16_t kError = sw::following_error;           // bit 13 in mode -1
constexpr std::uint16_t kReached = sw::target_reached;          // bit 10
constexpr std::uint16_t kModeBits = kAttained | kError | kReached;

struct Bench {
  PlantHal hal;
  unit::PositioningUnit<float> unit;

  static constexpr double kTrueMassKg = 0.2;
  static constexpr float kGuessedMassKg = 1.0f;

  explicit Bench(bool pressures = true) {
    hal.plant.has_pressures = pressures;
    hal.plant.truth.moving_mass_kg = kTrueMassKg;
    hal.plant.power_up(0.1);
    // What the routine has to find out: the data sheet's guesses are off.
    auto p = unit.parameters();
    p.axis_model.model.moving_mass_kg = kGuessedMassKg;
    p.axis_model.model.valve_overlap = 0.03f;
    p.axis_model.model.friction_n = 10.0f;
    EXPECT_TRUE(unit.set_parameters(p));
  }

  void tick() {
    unit.tick(hal);
    hal.advance();
  }
  void run_ms(int ms) {
    for (int i = 0; i < ms / 2; ++i) tick();
  }
  template <typename Pred>
  bool run_until(Pred pred, int max_ms) {
    for (int i = 0; i < max_ms / 2; ++i) {
      tick();
      if (pred()) return true;
    }
    return false;
  }
  ModbusException write(std::uint16_t addr, std::initializer_list<std::uint16_t> v) {
    const std::vector<std::uint16_t> values(v);
    return unit::write_holding(unit, addr, static_cast<std::uint16_t>(values.size()),
                               values.data());
  }
  void controlword(std::uint16_t word) {
    ASSERT_EQ(write(0, {word}), ModbusException::none);
    tick();
  }
  ModbusException mode(std::int16_t m) { return write(1, {static_cast<std::uint16_t>(m)}); }
  std::uint16_t statusword() const { return unit.snapshot().statusword; }
  // The command of the last tick is the unit's safe command (closed centre by default).
  bool valve_safe() const { return unit.snapshot().u == unit.parameters().unit.safe_valve_command; }
  std::uint16_t mode_bits() const { return statusword() & kModeBits; }
  unit::DriveState state() const { return unit.state(); }
  std::uint16_t input(std::uint16_t addr) {
    std::uint16_t r = 0;
    EXPECT_EQ(unit::read_input(unit, addr, 1, &r), ModbusException::none);
    return r;
  }
  CommissioningStatus report_state() {
    return static_cast<CommissioningStatus>(input(kStateRegister));
  }
  std::uint16_t report_error() { return input(kStateRegister + 3); }

  bool enable() {
    run_ms(10);
    controlword(0x06);
    controlword(0x07);
    controlword(0x0F);
    return state() == unit::DriveState::operation_enabled;
  }
  // Mode -1, enabled, then the bit-4 edge.
  void start() {
    ASSERT_EQ(mode(unit::kModeCommissioning), ModbusException::none);
    ASSERT_TRUE(enable());
    controlword(0x1F);
  }
  bool run_to_end(int max_ms = 120'000) {
    return run_until([&] { return report_state() != CommissioningStatus::running; }, max_ms);
  }
  double axis_row(const char* name) const {
    const auto* d = unit::parameter_named<float>(name);
    EXPECT_NE(d, nullptr) << name;
    return d != nullptr ? d->get(unit.parameters()) : 0.0;
  }
};

TEST(UnitCommissioningMode, ModeMinusOneIsAcceptedAndZeroRefused) {
  Bench b;
  EXPECT_EQ(b.mode(0), ModbusException::illegal_data_value);
  EXPECT_EQ(b.mode(2), ModbusException::illegal_data_value);
  EXPECT_EQ(b.mode(-4), ModbusException::illegal_data_value);  // -2 records, -3 force mode
  EXPECT_EQ(b.mode(7), ModbusException::illegal_data_value);   // 6 is homing
  EXPECT_EQ(b.mode(-1), ModbusException::none);
  b.tick();
  EXPECT_EQ(static_cast<std::int16_t>(b.input(1)), -1);  // 0x6061 shows the mode in effect
}

TEST(UnitCommissioningMode, StartsOnTheRisingEdgeOfBit4Only) {
  Bench b;
  ASSERT_EQ(b.mode(-1), ModbusException::none);
  b.run_ms(10);
  // Bit 4 held high through the enable sequence starts nothing.
  b.controlword(0x16);
  b.controlword(0x17);
  b.controlword(0x1F);
  b.run_ms(10);
  ASSERT_EQ(b.state(), unit::DriveState::operation_enabled);
  EXPECT_EQ(b.report_state(), CommissioningStatus::idle);
  EXPECT_EQ(b.mode_bits(), kReached);  // not started
  EXPECT_TRUE(b.valve_safe());         // the safe command: no law runs in mode -1
  b.controlword(0x0F);
  b.controlword(0x1F);
  EXPECT_EQ(b.report_state(), CommissioningStatus::running);
  EXPECT_EQ(b.mode_bits(), 0);  // running
  // In Profile Position the same edge is a set-point, never a start.
  Bench pp;
  ASSERT_TRUE(pp.enable());
  pp.controlword(0x1F);
  pp.run_ms(20);
  EXPECT_EQ(pp.report_state(), CommissioningStatus::idle);
}

TEST(UnitCommissioningMode, StatuswordAndRegistersThroughThePhasesToTheModel) {
  Bench b;
  b.start();
  std::vector<std::uint16_t> phases;
  std::uint16_t last_progress = 0;
  const bool ended = b.run_until(
      [&] {
        const std::uint16_t phase = b.input(601);
        const std::uint16_t progress = b.input(602);
        EXPECT_GE(progress, last_progress);
        last_progress = progress;
        if (b.report_state() == CommissioningStatus::running) {
          EXPECT_EQ(b.mode_bits(), 0) << "phase " << phase;
          if (phases.empty() || phases.back() != phase) phases.push_back(phase);
        }
        return b.report_state() != CommissioningStatus::running;
      },
      120'000);
  ASSERT_TRUE(ended);
  ASSERT_EQ(b.report_state(), CommissioningStatus::done) << "error " << b.report_error();
  // Settle, movement test, its settle, static ramps, velocity runs, burst, responses.
  EXPECT_EQ(phases, (std::vector<std::uint16_t>{1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ(b.input(602), 100);
  EXPECT_EQ(b.mode_bits(), kAttained | kReached);
  EXPECT_EQ(b.state(), unit::DriveState::operation_enabled);
  // The figures as input registers, and the model written into the axis model.
  const auto& f = b.unit.commissioning().figures;
  std::uint16_t r[2] = {};
  ASSERT_EQ(unit::read_input(b.unit, 636, 2, r), ModbusException::none);  // moving_mass_kg
  EXPECT_EQ(unit::get_f32(r), f.moving_mass_kg);
  EXPECT_NEAR(f.moving_mass_kg, Bench::kTrueMassKg, Bench::kTrueMassKg * 0.25);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::none);
  EXPECT_EQ(b.axis_row("axis_model.identified"), 1.0);
  EXPECT_FLOAT_EQ(static_cast<float>(b.axis_row("axis_model.moving_mass")), f.moving_mass_kg);
  EXPECT_FLOAT_EQ(static_cast<float>(b.axis_row("axis_model.valve_overlap")), f.overlap);
  EXPECT_NEAR(b.axis_row("axis_model.valve_overlap"), 0.015, 0.015 * 0.25);
  // The piston stayed inside the soft limits.
  EXPECT_GT(b.hal.plant.min_x_m, 0.005);
  EXPECT_LT(b.hal.plant.max_x_m, 0.195);
}

TEST(UnitCommissioningMode, HaltAbortsWithTheSafeCommand) {
  Bench b;
  b.start();
  b.run_ms(3000);  // into the static ramps
  ASSERT_EQ(b.report_state(), CommissioningStatus::running);
  b.controlword(0x10F);  // halt
  EXPECT_EQ(b.report_state(), CommissioningStatus::error);
  EXPECT_EQ(b.report_error(), static_cast<std::uint16_t>(CommissioningError::aborted));
  EXPECT_TRUE(b.valve_safe());
  EXPECT_TRUE(b.statusword() & kError);
  b.run_ms(500);
  EXPECT_EQ(b.mode_bits(), kError | kReached);  // error, the piston at rest
  EXPECT_EQ(b.axis_row("axis_model.identified"), 0.0);
}

TEST(UnitCommissioningMode, QuickStopAborts) {
  Bench b;
  b.start();
  b.run_ms(3000);
  ASSERT_EQ(b.report_state(), CommissioningStatus::running);
  b.controlword(0x0B);  // quick stop
  EXPECT_EQ(b.report_state(), CommissioningStatus::error);
  EXPECT_EQ(b.report_error(), static_cast<std::uint16_t>(CommissioningError::aborted));
  EXPECT_TRUE(b.valve_safe());
  b.run_ms(100);
  EXPECT_TRUE(b.valve_safe());  // no law brakes in mode -1: the valve stays closed
}

TEST(UnitCommissioningMode, DisableAndFaultAbort) {
  Bench b;
  b.start();
  b.run_ms(2000);
  ASSERT_EQ(b.report_state(), CommissioningStatus::running);
  b.controlword(0x07);  // disable operation
  EXPECT_EQ(b.report_error(), static_cast<std::uint16_t>(CommissioningError::aborted));

  Bench f;
  f.start();
  f.run_ms(2000);
  ASSERT_EQ(f.report_state(), CommissioningStatus::running);
  // The communication watchdog: no PLC request for 20 ms.
  ASSERT_EQ(f.write(16, {20}), ModbusException::none);
  f.run_ms(40);
  EXPECT_EQ(f.unit.snapshot().error_code, ErrorCode::communication_watchdog);
  EXPECT_EQ(f.report_state(), CommissioningStatus::error);
  EXPECT_EQ(f.report_error(), static_cast<std::uint16_t>(CommissioningError::aborted));
  EXPECT_TRUE(f.valve_safe());
}

TEST(UnitCommissioningMode, SwappedTubingRefusesTheEnableUntilATestPasses) {
  Bench b;
  b.hal.plant.tubing_swapped = true;
  b.start();
  ASSERT_TRUE(b.run_until([&] { return b.state() == unit::DriveState::fault; }, 20'000));
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::tubing_swapped);
  EXPECT_EQ(b.report_error(), static_cast<std::uint16_t>(CommissioningError::tubing_swapped));
  EXPECT_TRUE(b.valve_safe());
  // From the verdict on the valve stays closed: the piston goes nowhere (how far the
  // movement test itself may move it is the routine's, tests/firmware/commissioning_routine_test).
  const double at_fault_m = b.hal.plant.x_m;
  b.run_ms(1000);
  EXPECT_TRUE(b.valve_safe());
  EXPECT_NEAR(b.hal.plant.x_m, at_fault_m, 0.5e-3);
  // A fault reset clears the Fault, not the latch: Profile Position is refused again.
  b.controlword(0x00);
  b.controlword(0x80);
  b.controlword(0x00);
  ASSERT_EQ(b.state(), unit::DriveState::switch_on_disabled);
  ASSERT_EQ(b.mode(1), ModbusException::none);
  EXPECT_FALSE(b.enable());
  b.tick();  // Fault reaction active, then Fault
  EXPECT_EQ(b.state(), unit::DriveState::fault);
  EXPECT_EQ(b.unit.snapshot().error_code, ErrorCode::tubing_swapped);
  // Commissioning may enable, to run the movement test again on the repaired tubing.
  b.controlword(0x80);
  b.controlword(0x00);
  b.hal.plant.tubing_swapped = false;
  b.start();
  ASSERT_EQ(b.state(), unit::DriveState::operation_enabled);
  ASSERT_TRUE(b.run_until([&] { return b.input(601) >= 4; }, 20'000));  // past the test
  EXPECT_EQ(b.unit.installation_fault(), ErrorCode::none);
  b.controlword(0x10F);  // halt: the rest of the routine is not needed here
  b.controlword(0x06);
  ASSERT_EQ(b.mode(1), ModbusException::none);
  EXPECT_TRUE(b.enable());
}

TEST(UnitCommissioningMode, TheModelIsSavedRestoredAndTheProductLawFollowsIt) {
  Bench b;
  auto p = b.unit.parameters();
  p.law_kind = fw::control::LawKind::product_smc;
  ASSERT_TRUE(b.unit.set_parameters(p));
  const auto& law_model = b.unit.law().params().product_smc.model;
  EXPECT_EQ(law_model.moving_mass_kg, Bench::kGuessedMassKg);  // the axis model, in the law
  const auto schedule = b.unit.law().params().product_smc.schedule;
  const auto before = fw::control::scheduled_gains(schedule, law_model, 0.1f);
  b.start();
  ASSERT_TRUE(b.run_to_end());
  ASSERT_EQ(b.report_state(), CommissioningStatus::done) << "error " << b.report_error();
  const float mass = b.unit.parameters().axis_model.model.moving_mass_kg;
  EXPECT_EQ(law_model.moving_mass_kg, mass);
  EXPECT_EQ(law_model.valve_overlap, b.unit.parameters().axis_model.model.valve_overlap);
  const auto after = fw::control::scheduled_gains(schedule, law_model, 0.1f);
  // Five times lighter: the air spring rings about sqrt(5) faster.
  EXPECT_GT(after.natural_frequency_rad_s, 1.8f * before.natural_frequency_rad_s);

  // Saved (disabled, as holding 100 wants) and restored into a fresh unit.
  b.controlword(0x06);
  std::uint8_t blob[unit::PositioningUnit<float>::kBlobSize];
  const std::size_t size = b.unit.save_parameter_blob(blob, sizeof blob);
  ASSERT_GT(size, 0u);
  unit::PositioningUnit<float> fresh;
  EXPECT_EQ(fresh.parameters().axis_model.identified, 0);
  ASSERT_TRUE(fresh.load_parameter_blob(blob, size));
  EXPECT_EQ(fresh.parameters().axis_model.identified, 1);
  EXPECT_EQ(fresh.parameters().axis_model.model.moving_mass_kg, mass);
  EXPECT_EQ(fresh.law().params().product_smc.model.moving_mass_kg, mass);
  EXPECT_EQ(fresh.parameters().law_kind, fw::control::LawKind::product_smc);
  // And over the register map: holding 3010-3011 is axis_model.moving_mass.
  std::uint16_t r[2] = {};
  ASSERT_EQ(unit::read_holding(fresh, 3010, 2, r), ModbusException::none);
  EXPECT_EQ(unit::get_f32(r), mass);
}

// A blob saved while the model was the product law's (holding 2500-2524, 2570) loads
// into the axis model.
TEST(UnitCommissioningMode, ABlobWithTheOldModelAddressesLoadsIntoTheAxisModel) {
  unit::UnitParameters<float> p{};
  p.axis_model.model.moving_mass_kg = 3.5f;
  p.axis_model.model.friction_n = 42.0f;
  std::uint8_t blob[unit::kParameterBlobSize<float>];
  const std::size_t size = unit::serialize_parameters(p, blob, sizeof blob);
  ASSERT_GT(size, 0u);
  // Rewrite the records of holding 3010 and 3026 to their old addresses, fix the CRC.
  const auto be16 = [&](std::size_t at) {
    return static_cast<std::uint16_t>(blob[at] << 8 | blob[at + 1]);
  };
  int moved = 0;
  for (std::size_t at = unit::kBlobHeaderSize; at + unit::kBlobCrcSize < size;
       at += unit::kBlobRecordSize) {
    const std::uint16_t old = be16(at) == 3010 ? 2510 : (be16(at) == 3026 ? 2570 : 0);
    if (old == 0) continue;
    blob[at] = static_cast<std::uint8_t>(old >> 8);
    blob[at + 1] = static_cast<std::uint8_t>(old);
    ++moved;
  }
  ASSERT_EQ(moved, 2);
  const std::uint32_t crc = unit::crc32(blob, size - unit::kBlobCrcSize);
  for (int i = 0; i < 4; ++i) blob[size - 4 + i] = static_cast<std::uint8_t>(crc >> (24 - 8 * i));
  unit::UnitParameters<float> loaded{};
  ASSERT_EQ(unit::deserialize_parameters(blob, size, loaded), unit::BlobStatus::ok);
  EXPECT_EQ(loaded.axis_model.model.moving_mass_kg, 3.5f);
  EXPECT_EQ(loaded.axis_model.model.friction_n, 42.0f);
}

TEST(UnitCommissioningMode, TheSupplyParameterMovesTheLawsModel) {
  Bench b;
  std::uint16_t r[2];
  unit::put_f32(r, 5.013e5f);
  ASSERT_EQ(b.write(3012, {r[0], r[1]}), ModbusException::none);  // axis_model.supply
  EXPECT_EQ(b.unit.law().params().product_smc.model.supply_pa, 5.013e5f);
  EXPECT_EQ(b.unit.parameters().law.product_smc.model.supply_pa, 5.013e5f);
}

TEST(UnitCommissioningMode, TheMastersCommissionCommandRunsItToTheResult) {
  Bench b;
  b.run_ms(10);
  unit::Cia402Master master;
  unit::PlcObjects plc = b.unit.plc();
  unit::MasterProgress progress = unit::MasterProgress::busy;
  bool saw_running = false;
  for (int i = 0; i < 60'000 && progress == unit::MasterProgress::busy; ++i) {
    progress = master.commission(b.statusword(), plc);
    b.unit.set_plc(plc);
    b.tick();
    saw_running = saw_running || master.routine_running();
  }
  EXPECT_TRUE(saw_running);
  ASSERT_EQ(progress, unit::MasterProgress::done) << "error " << b.report_error();
  EXPECT_EQ(b.report_state(), CommissioningStatus::done);
  EXPECT_EQ(plc.mode_of_operation, unit::kModeCommissioning);
  EXPECT_EQ(plc.controlword & cw::new_set_point, 0);  // bit 4 left low for the next edge

  // An installation fault: refused, with the unit in Fault.
  Bench s;
  s.hal.plant.tubing_swapped = true;
  s.run_ms(10);
  unit::Cia402Master m2;
  unit::PlcObjects p2 = s.unit.plc();
  progress = unit::MasterProgress::busy;
  for (int i = 0; i < 20'000 && progress == unit::MasterProgress::busy; ++i) {
    progress = m2.commission(s.statusword(), p2);
    s.unit.set_plc(p2);
    s.tick();
  }
  EXPECT_EQ(progress, unit::MasterProgress::refused);
  EXPECT_EQ(s.unit.snapshot().error_code, ErrorCode::tubing_swapped);
}

}  // namespace
}  // namespace servopneu::test
