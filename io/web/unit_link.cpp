#include "io/web/unit_link.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/plc/cia402_master.hpp"
#include "firmware/unit/plc/plc_holding.hpp"
#include "firmware/unit/parameters/parameter_registers.hpp"
#include "firmware/unit/plc/register_map.hpp"

namespace servopneu::io::web {
namespace {

using fw::unit::ModbusException;
using Params = fw::unit::UnitParameters<float>;
namespace cw = fw::unit::cw;
namespace sw = fw::unit::sw;
template <typename T>
constexpr const auto& kTable = fw::unit::kParameterTable<T>;
constexpr std::size_t kRows = fw::unit::kParameterCount<float>;

using fw::unit::MasterProgress;
using fw::unit::PlcObjects;
// The PLC objects (holding 0-16) as one block: the CiA 402 master steps them and the
// link writes what a step changed.
constexpr std::uint16_t kPlcBase = fw::dictionary::holding::kPlcObjects.first;
constexpr std::uint16_t kPlcCount = fw::unit::regs::kHoldingPlcCount;
constexpr std::uint16_t kInputStatusword = 0;
constexpr std::uint16_t kInputPosition = 2;
// The page's requests never feed the PLC's communication watchdog (docs/operating-window.md).
constexpr auto kPage = fw::unit::RequestOrigin::local_page;
// A state change takes one tick per transition; 50 ticks (100 ms) is ample.
constexpr int kWaitTicks = 50;

CommandResult fail(std::string message) {
  return {false, std::move(message)};
}
CommandResult done(std::string message) {
  return {true, std::move(message)};
}

std::uint16_t row_address(std::size_t row) {
  return kTable<float>[row].address;
}

// Rows first..last have adjacent addresses (one request can carry them): true within a
// block, false across the gaps between blocks (docs/plc.md "Address blocks").
bool rows_adjacent(std::size_t first, std::size_t last) {
  return std::size_t{row_address(last)} - row_address(first) == 2 * (last - first);
}

int find_row(const std::string& name) {
  for (std::size_t k = 0; k < kRows; ++k) {
    if (name == kTable<float>[k].name) return static_cast<int>(k);
  }
  return -1;
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

bool controller_running(std::uint16_t statusword) {
  // Operation enabled, Quick stop active, Fault reaction active: parameters are locked.
  const fw::unit::DriveState state = fw::unit::decode_drive_state(statusword);
  return fw::unit::controller_active(state) || state == fw::unit::DriveState::fault_reaction_active;
}

}  // namespace

const char* exception_text(ModbusException e) {
  switch (e) {
    case ModbusException::none:
      return "ok";
    case ModbusException::illegal_function:
      return "illegal function (01)";
    case ModbusException::illegal_data_address:
      return "illegal data address (02)";
    case ModbusException::illegal_data_value:
      return "value refused by the unit (03)";
    case ModbusException::server_device_failure:
      return "device failure (04)";
    case ModbusException::server_device_busy:
      return "the control tick did not answer in time (06, busy)";
  }
  return "unknown exception";
}

const char* drive_state_name(fw::unit::DriveState state) {
  using fw::unit::DriveState;
  switch (state) {
    case DriveState::not_ready_to_switch_on:
      return "Not ready to switch on";
    case DriveState::switch_on_disabled:
      return "Switch on disabled";
    case DriveState::ready_to_switch_on:
      return "Ready to switch on";
    case DriveState::switched_on:
      return "Switched on";
    case DriveState::operation_enabled:
      return "Operation enabled";
    case DriveState::quick_stop_active:
      return "Quick stop active";
    case DriveState::fault_reaction_active:
      return "Fault reaction active";
    case DriveState::fault:
      return "Fault";
  }
  return "?";
}

const char* error_code_text(fw::unit::ErrorCode code) {
  return fw::unit::error_text(code);  // the error-code dictionary (error_code.hpp)
}

bool UnitLink::read_holding(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                            std::string* error) {
  modbus::RegisterRequest request;
  request.origin = kPage;
  request.kind = modbus::RequestKind::read_holding;
  request.address = address;
  request.count = count;
  const modbus::RegisterReply reply = mailbox_.transact(request);
  if (reply.exception != ModbusException::none) {
    if (error) *error = exception_text(reply.exception);
    return false;
  }
  std::copy_n(reply.values.begin(), count, out);
  return true;
}

bool UnitLink::read_input(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                          std::string* error) {
  modbus::RegisterRequest request;
  request.origin = kPage;
  request.kind = modbus::RequestKind::read_input;
  request.address = address;
  request.count = count;
  const modbus::RegisterReply reply = mailbox_.transact(request);
  if (reply.exception != ModbusException::none) {
    if (error) *error = exception_text(reply.exception);
    return false;
  }
  std::copy_n(reply.values.begin(), count, out);
  return true;
}

bool UnitLink::write_holding(std::uint16_t address, std::uint16_t count,
                             const std::uint16_t* values, std::string* error) {
  modbus::RegisterRequest request;
  request.origin = kPage;
  request.kind = modbus::RequestKind::write_holding;
  request.address = address;
  request.count = count;
  std::copy_n(values, count, request.values.begin());
  const modbus::RegisterReply reply = mailbox_.transact(request);
  if (reply.exception != ModbusException::none) {
    if (error) *error = exception_text(reply.exception);
    return false;
  }
  return true;
}

bool UnitLink::read_plc_objects(PlcObjects& plc, std::string* error) {
  std::uint16_t image[kPlcCount];
  if (!read_holding(kPlcBase, kPlcCount, image, error)) return false;
  if (!fw::unit::detail::decode_plc(image, plc)) {
    if (error) *error = "the unit's PLC objects (holding 0-16) do not decode";
    return false;
  }
  return true;
}

bool UnitLink::write_plc_objects(const PlcObjects& before, const PlcObjects& after,
                                 std::string* error) {
  std::uint16_t old_image[kPlcCount];
  std::uint16_t new_image[kPlcCount];
  fw::unit::detail::encode_plc(before, old_image);
  fw::unit::detail::encode_plc(after, new_image);
  int first = -1, last = -1;
  for (int i = 0; i < kPlcCount; ++i) {
    if (old_image[i] == new_image[i]) continue;
    if (first < 0) first = i;
    last = i;
  }
  if (first < 0) return true;
  // One request: the unit takes the objects of a step (a target with its bit 4) together.
  return write_holding(static_cast<std::uint16_t>(kPlcBase + first),
                       static_cast<std::uint16_t>(last - first + 1), new_image + first, error);
}

template <typename Step>
bool UnitLink::drive(Step step, PlcObjects& plc, MasterProgress& progress, int& steps,
                     std::string* error) {
  if (!read_plc_objects(plc, error)) return false;
  progress = MasterProgress::busy;
  // Each read waits for the next tick, so the master steps once per tick.
  for (steps = 1; steps <= kWaitTicks; ++steps) {
    std::uint16_t statusword = 0;
    if (!read_input(kInputStatusword, 1, &statusword, error)) return false;
    PlcObjects next = plc;
    progress = step(statusword, next);
    if (!write_plc_objects(plc, next, error)) return false;
    plc = next;
    if (progress != MasterProgress::busy) return true;
  }
  return true;  // still busy after kWaitTicks
}

bool UnitLink::locked_out(std::string* error) {
  PlcObjects plc;
  if (!read_plc_objects(plc, error)) return false;
  return plc.watchdog_ms != 0;
}

CommandResult UnitLink::locked_or_failed() {
  std::string error;
  if (locked_out(&error)) {
    return fail(
        "locked out: a PLC is in control (communication watchdog armed, holding 16 != 0); "
        "the operating window only watches");
  }
  if (!error.empty()) return fail("the unit did not answer: " + error);
  return done("");
}

CommandResult UnitLink::enable() {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  fw::unit::Cia402Master master;
  PlcObjects plc;
  MasterProgress progress{};
  int steps = 0;
  std::string error;
  const auto step = [&](std::uint16_t s, PlcObjects& p) { return master.enable(s, p); };
  if (!drive(step, plc, progress, steps, &error)) return fail("enable: " + error);
  if (progress == MasterProgress::refused)
    return fail("the unit is in Fault: reset the fault first");
  if (progress == MasterProgress::busy) return fail("the unit did not reach Operation enabled");
  return done(steps == 1 ? "already enabled" : "Operation enabled");
}

CommandResult UnitLink::disable() {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  fw::unit::Cia402Master master;
  PlcObjects plc;
  MasterProgress progress{};
  int steps = 0;
  std::string error;
  const auto step = [&](std::uint16_t s, PlcObjects& p) { return master.disable(s, p); };
  if (!drive(step, plc, progress, steps, &error)) return fail("shutdown: " + error);
  if (progress == MasterProgress::refused) return fail("the unit is in Fault");
  if (progress == MasterProgress::busy) return fail("the unit did not reach Ready to switch on");
  return done("disabled (Ready to switch on)");
}

CommandResult UnitLink::fault_reset() {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  fw::unit::Cia402Master master;
  PlcObjects plc;
  MasterProgress progress{};
  int steps = 0;
  std::string error;
  const auto step = [&](std::uint16_t s, PlcObjects& p) { return master.fault_reset(s, p); };
  if (!drive(step, plc, progress, steps, &error)) return fail("fault reset: " + error);
  if (progress != MasterProgress::done) {
    PlcObjects released = plc;
    master.cancel(released);  // bit 7 low again
    write_plc_objects(plc, released, nullptr);
    return fail("fault persists: its cause is still present");
  }
  return done("fault reset (Switch on disabled)");
}

CommandResult UnitLink::set_point(std::int32_t target_nm, bool relative, double velocity_m_s) {
  if (!(velocity_m_s >= 0) || velocity_m_s * 1e6 > 2147483647.0) {
    return fail("velocity out of range");
  }
  fw::unit::MasterSetPoint set_point;
  set_point.target_position_nm = target_nm;
  set_point.relative = relative;
  const auto velocity_um_s = static_cast<std::uint32_t>(std::llround(velocity_m_s * 1e6));
  fw::unit::Cia402Master master;
  PlcObjects plc;
  MasterProgress progress{};
  int steps = 0;
  std::string error;
  const auto step = [&](std::uint16_t s, PlcObjects& p) {
    // The page's speed goes with the target (the same request); the ramps stay the unit's.
    p.profile_velocity_um_s = velocity_um_s;
    return master.move(s, set_point, p);
  };
  if (!drive(step, plc, progress, steps, &error)) return fail("set-point: " + error);
  if (progress == MasterProgress::refused) return fail("not enabled: enable first");
  if (progress == MasterProgress::busy) {
    PlcObjects released = plc;
    master.cancel(released);  // bit 4 low again
    write_plc_objects(plc, released, nullptr);
    return fail("set-point not acknowledged by the unit");
  }
  return done("set-point " + format_number(target_nm * 1e-6) + " mm" +
              (relative ? " (relative)" : ""));
}

CommandResult UnitLink::go_to(double position_m, bool relative, double velocity_m_s) {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  const double nm = std::round(position_m * 1e9);
  if (!std::isfinite(nm) || std::fabs(nm) > std::numeric_limits<std::int32_t>::max()) {
    return fail("position out of range");
  }
  return set_point(static_cast<std::int32_t>(nm), relative, velocity_m_s);
}

CommandResult UnitLink::jog_start(int direction, double velocity_m_s) {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  // soft_limit_min, soft_limit_max: rows 2 and 3.
  std::uint16_t limits[4] = {};
  std::string error;
  if (!read_holding(row_address(2), 4, limits, &error)) return fail(error);
  const std::int32_t target = fw::unit::get_i32(direction > 0 ? limits + 2 : limits);
  return set_point(target, false, velocity_m_s);
}

CommandResult UnitLink::jog_stop() {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  std::uint16_t position[2] = {};
  std::string error;
  if (!read_input(kInputPosition, 2, position, &error)) return fail(error);
  // A new set-point at the present position: the demand brakes on its ramp and returns.
  return set_point(fw::unit::get_i32(position), false, 0.0);
}

CommandResult UnitLink::halt(bool on) {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  PlcObjects plc;
  std::string error;
  if (!read_plc_objects(plc, &error)) return fail(error);
  PlcObjects halted = plc;
  fw::unit::Cia402Master::halt(on, halted);
  if (!write_plc_objects(plc, halted, &error)) return fail("halt: " + error);
  return done(on ? "halted" : "halt released");
}

bool UnitLink::read_fault_history(std::vector<FaultEntry>& out, std::uint32_t& count,
                                  std::string* error) {
  using fw::unit::FaultHistory;
  constexpr auto kRegisters = static_cast<std::uint16_t>(
      fw::unit::kFaultEntriesOffset + FaultHistory::kCapacity * fw::unit::kFaultEntryRegisters);
  std::uint16_t regs[kRegisters] = {};
  constexpr std::uint16_t base = fw::dictionary::input::kFaultHistory.first;
  if (!read_input(base, kRegisters, regs, error)) return false;
  count = fw::unit::get_u32(regs);
  out.clear();
  const std::size_t filled = std::min<std::size_t>(count, FaultHistory::kCapacity);
  // Entry k's fields are objects 1 + 3k (code), + 1 (cycle), + 2 (time_ms) of the block.
  const auto field = [&](std::size_t k, std::size_t f) {
    const auto o = fw::unit::fault_history_object(1 + k * 3 + f);
    return fw::unit::detail::get_object(o.type, regs + (o.address - base));
  };
  for (std::size_t k = 0; k < filled; ++k) {
    out.push_back({static_cast<std::uint16_t>(field(k, 0)), static_cast<std::uint32_t>(field(k, 1)),
                   static_cast<std::uint32_t>(field(k, 2))});
  }
  return true;
}

bool UnitLink::read_parameters(std::vector<ParameterValue>& out, std::string* error) {
  std::uint16_t regs[2 * kRows];
  constexpr std::size_t kChunkRows = 62;  // 124 registers, <= 125 per read
  for (std::size_t first = 0; first < kRows;) {
    // One read per run of adjacent objects (the gaps between blocks answer 02).
    std::size_t last = first;
    while (last + 1 < kRows && last + 1 - first < kChunkRows && rows_adjacent(first, last + 1))
      ++last;
    if (!read_holding(row_address(first), static_cast<std::uint16_t>(2 * (last - first + 1)),
                      regs + 2 * first, error)) {
      return false;
    }
    first = last + 1;
  }
  out.clear();
  for (std::size_t k = 0; k < kRows; ++k) {
    const auto& d = kTable<float>[k];
    const double value = d.type == fw::unit::ParamType::f32
                             ? static_cast<double>(fw::unit::get_f32(regs + 2 * k))
                             : static_cast<double>(fw::unit::get_i32(regs + 2 * k));
    out.push_back({k, row_address(k), &d, value});
  }
  return true;
}

CommandResult UnitLink::write_parameters(
    const std::vector<std::pair<std::string, double>>& values) {
  if (values.empty()) return fail("no parameter given");
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  std::size_t lo = kRows, hi = 0;
  for (const auto& [name, value] : values) {
    const int row = find_row(name);
    if (row < 0) return fail("unknown parameter '" + name + "'");
    const auto& d = kTable<float>[row];
    // An f32 row travels as float32: the unit checks the rounded value (0.01 becomes
    // 0.0099999998, below a row minimum of 0.01), so the page checks the same number.
    const double sent =
        d.type == fw::unit::ParamType::f32 ? static_cast<double>(static_cast<float>(value)) : value;
    if (!fw::unit::value_in_range(d, sent)) {
      return fail("parameter '" + name + "' = " + format_number(sent) + " refused: outside [" +
                  format_number(d.min) + ", " + format_number(d.max) + "] " + d.unit +
                  (d.type == fw::unit::ParamType::i32 ? " (integer)" : ""));
    }
    lo = std::min(lo, static_cast<std::size_t>(row));
    hi = std::max(hi, static_cast<std::size_t>(row));
  }
  // One request (<= 123 registers) so the unit checks the rows as one set.
  const std::size_t span = hi - lo + 1;
  if (2 * span > fw::unit::regs::kMaxWriteCount || !rows_adjacent(lo, hi)) {
    return fail(
        "parameters too far apart for one write (adjacent objects of one block, at most 61)");
  }
  std::uint16_t regs[fw::unit::regs::kMaxWriteCount];
  std::string error;
  if (!read_holding(row_address(lo), static_cast<std::uint16_t>(2 * span), regs, &error)) {
    return fail(error);
  }
  Params scratch{};
  for (const auto& [name, value] : values) {
    const auto row = static_cast<std::size_t>(find_row(name));
    const auto& d = kTable<float>[row];
    if (name == "cycle_time") {
      // The only cycle_time the unit accepts is the period its host ticks at, which is
      // therefore the present value (docs/plc.md "Who may write what").
      const std::int32_t tick_us = fw::unit::get_i32(regs + 2 * (row - lo));
      if (value != tick_us) {
        return fail("parameter 'cycle_time' = " + format_number(value) +
                    " refused: this target ticks every " + std::to_string(tick_us) +
                    " us and runs only at that period");
      }
    }
    d.set(scratch, value);
    fw::unit::encode_parameter(d, scratch, regs + 2 * (row - lo));
  }
  if (write_holding(row_address(lo), static_cast<std::uint16_t>(2 * span), regs, &error)) {
    return done("written");
  }
  std::string names;
  for (const auto& [name, value] : values) names += (names.empty() ? "'" : ", '") + name + "'";
  std::uint16_t statusword = 0;
  if (read_input(kInputStatusword, 1, &statusword, nullptr) && controller_running(statusword)) {
    return fail("parameter " + names +
                " refused while enabled: parameters are writable only outside Operation "
                "enabled, Quick stop active and Fault reaction active (disable first)");
  }
  return fail("parameter " + names + ": " + error +
              "; in range, but the set breaks a cross-row rule (soft_limit_min < "
              "soft_limit_max, ssi_min_count < ssi_max_count) or the law's own rules (e.g. "
              "u_min < u_max)");
}

CommandResult UnitLink::save_parameters() {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  namespace status = fw::unit::param_status;
  const auto save = static_cast<std::uint16_t>(fw::unit::ParameterCommand::save);
  std::string error;
  if (!write_holding(fw::unit::regs::kHoldingParamCommand, 1, &save, &error)) {
    std::uint16_t statusword = 0;
    if (read_input(kInputStatusword, 1, &statusword, nullptr) && controller_running(statusword))
      return fail("save refused while enabled: disable first (holding 100, like every parameter)");
    return fail("save (holding 100 = 1): " + error);
  }
  // Each read waits for the next tick: 1000 reads are about 2 s.
  for (int i = 0; i < 1000; ++i) {
    std::uint16_t state = 0;
    if (!read_holding(fw::unit::regs::kHoldingParamCommand, 1, &state, &error)) return fail(error);
    if (state == status::idle_ok) return done("parameters saved to the store (holding 100)");
    if (state == (status::failed | save)) {
      return fail(
          "save failed (holding 100 reads 0x0201): no parameter store (start serve with "
          "--params FILE) or the store could not write");
    }
  }
  return fail("save: the store did not answer within 2 s (holding 100 still pending)");
}

}  // namespace servopneu::io::web
