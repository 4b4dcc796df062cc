#include "io/web/unit_link.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "firmware/commissioning/commissioning_objects.hpp"
#include "firmware/commissioning/commissioning_result.hpp"
#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/unit/parameters/parameter_registers.hpp"
#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/plc/cia402_master.hpp"
#include "firmware/unit/plc/input_registers.hpp"
#include "firmware/unit/plc/plc_holding.hpp"
#include "firmware/unit/plc/register_map.hpp"
#include "firmware/unit/record_objects.hpp"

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
constexpr std::uint16_t kInputPosition = 2;
constexpr std::uint16_t kInputErrorCode = 8;  // 0x603F (docs/plc.md)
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

// Why a name that is no parameter object is refused: it may be another kind of object.
std::string not_a_parameter_hint(const std::string& name) {
  for (const auto& row : fw::unit::kPlcObjects) {
    if (name == row.object.name) {
      return " (a PLC object, holding " + std::to_string(row.object.address) +
             ": not part of the parameter set)";
    }
  }
  std::string hint = " (no object of that name: the names are GET /api/parameters')";
  fw::unit::detail::for_each_input_object<float>([&](const fw::dictionary::ObjectInfo& o) {
    if (name == o.name) {
      hint = " (input " + std::to_string(o.address) + ", read-only: the unit reports it)";
    }
  });
  return hint;
}

std::string nothing_written(const std::vector<std::string>& problems) {
  std::string text;
  for (const std::string& p : problems) text += (text.empty() ? "" : "; ") + p;
  return text + (problems.size() > 1 ? " (" + std::to_string(problems.size()) + " problems)" : "") +
         "; nothing written";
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

bool UnitLink::transact(modbus::RequestKind kind, std::uint16_t address, std::uint16_t count,
                        const std::uint16_t* values, std::uint16_t* out, std::string* error) {
  modbus::RegisterRequest request;
  request.origin = kPage;
  request.kind = kind;
  request.address = address;
  request.count = count;
  if (values) std::copy_n(values, count, request.values.begin());
  const modbus::RegisterReply reply = mailbox_.transact(request);
  if (reply.exception != ModbusException::none) {
    if (error) *error = exception_text(reply.exception);
    return false;
  }
  if (out) std::copy_n(reply.values.begin(), count, out);
  return true;
}

bool UnitLink::read_holding(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                            std::string* error) {
  return transact(modbus::RequestKind::read_holding, address, count, nullptr, out, error);
}

bool UnitLink::read_input(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                          std::string* error) {
  return transact(modbus::RequestKind::read_input, address, count, nullptr, out, error);
}

bool UnitLink::write_holding(std::uint16_t address, std::uint16_t count,
                             const std::uint16_t* values, std::string* error) {
  return transact(modbus::RequestKind::write_holding, address, count, values, nullptr, error);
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

void UnitLink::release_command_bits(fw::unit::Cia402Master& master, const PlcObjects& plc) {
  PlcObjects released = plc;
  master.cancel(released);
  write_plc_objects(plc, released, nullptr);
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
    release_command_bits(master, plc);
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
    // A page move is a Profile Position move, also after a commissioning run (mode -1).
    p.profile_velocity_um_s = velocity_um_s;
    p.mode_of_operation = fw::unit::kModeProfilePosition;
    return master.move(s, set_point, p);
  };
  if (!drive(step, plc, progress, steps, &error)) return fail("set-point: " + error);
  if (progress == MasterProgress::refused) return fail("not enabled: enable first");
  if (progress == MasterProgress::busy) {
    release_command_bits(master, plc);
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

CommandResult UnitLink::commission() {
  return start_routine(fw::unit::kModeCommissioning, {});
}

CommandResult UnitLink::home() {
  return start_routine(fw::unit::kModeHoming, {});
}

CommandResult UnitLink::start_record(int record_number) {
  constexpr int kRecords = static_cast<int>(fw::unit::kRecordCount);
  if (record_number < 1 || record_number > kRecords) {
    return fail("record " + std::to_string(record_number) + " refused: records are 1-" +
                std::to_string(kRecords) + " (holding 17, record_number)");
  }
  return start_routine(fw::unit::kModeRecords,
                       {.record_number = static_cast<std::uint16_t>(record_number)});
}

CommandResult UnitLink::press(double approach_m) {
  if (!std::isfinite(approach_m))
    return fail("press refused: the approach position must be a number (mm)");
  const double approach_nm = std::round(approach_m * 1e9);
  if (std::fabs(approach_nm) > 2147483647.0)
    return fail("press refused: the approach position is beyond holding 2's range");
  return start_routine(fw::unit::kModeForce,
                       {.approach_nm = static_cast<std::int32_t>(approach_nm)});
}

CommandResult UnitLink::start_routine(std::int16_t mode, RoutineStart start) {
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  const bool records = mode == fw::unit::kModeRecords;
  const bool force = mode == fw::unit::kModeForce;
  const std::string what = mode == fw::unit::kModeCommissioning ? "commissioning"
                           : mode == fw::unit::kModeHoming      ? "homing"
                           : force                              ? "press"
                                   : "record " + std::to_string(start.record_number);
  fw::unit::Cia402Master master;
  PlcObjects plc;
  MasterProgress progress{};
  int steps = 0;
  std::string error;
  // The master would wait for the routine's end (a commissioning takes a minute or so, a
  // record chain as long as its moves); the page only starts it here and then follows the
  // statusword and the unit's registers. Bit 12 may answer at once: a record's acknowledge,
  // or homing on the current position, which is attained in the tick it starts.
  const auto step = [&](std::uint16_t s, PlcObjects& p) {
    if (records) p.record_number = start.record_number;
    if (force) p.target_position_nm = start.approach_nm;
    const MasterProgress m = master.start_routine(mode, s, p);
    return m == MasterProgress::busy && master.routine_running() ? MasterProgress::done : m;
  };
  if (!drive(step, plc, progress, steps, &error)) return fail(what + ": " + error);
  if (progress == MasterProgress::done)
    return done(what + " started (mode " + std::to_string(mode) + ")");
  if (progress == MasterProgress::busy) {
    release_command_bits(master, plc);
    return fail("the " + what + " did not start");
  }
  std::uint16_t code = 0;
  if (mode == fw::unit::kModeCommissioning) {
    namespace row = fw::commissioning::report_row;
    if (read_input(fw::commissioning::report_address(row::error), 1, &code, nullptr) && code != 0)
      return fail(
          std::string("commissioning stopped: ") +
          fw::commissioning::error_text(static_cast<fw::commissioning::CommissioningError>(code)));
  }
  if (read_input(kInputErrorCode, 1, &code, nullptr) && code != 0) {
    return fail(what + " refused: fault " +
                error_code_text(static_cast<fw::unit::ErrorCode>(code)) +
                "; reset the fault first");
  }
  std::uint16_t statusword = 0;
  if (read_input(kInputStatusword, 1, &statusword, nullptr) &&
      (statusword & fw::unit::sw::following_error) != 0) {
    return fail(records ? what +
                              " ended in a record error (statusword bit 13; docs/plc.md "
                              "\"Position records\")"
                        : what + " ended in an error (statusword bit 13; docs/plc.md \"Homing\")");
  }
  return fail("the unit is in Fault: reset the fault first");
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

// Checks every row before anything is written; then writes the rows in runs of adjacent
// objects (one request each: the unit checks a run as one set), in address order, and
// writes the runs already taken back to their old values when the unit refuses one.
CommandResult UnitLink::write_parameters(
    const std::vector<std::pair<std::string, double>>& values) {
  if (values.empty()) return fail("no parameter given");
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  // 1. Each row alone: known, given once, in its range. Every problem is named.
  std::vector<std::string> problems;
  std::vector<bool> given(kRows, false);
  std::vector<std::pair<std::size_t, double>> rows;  // row, the value the unit receives
  for (const auto& [name, value] : values) {
    const int row = find_row(name);
    if (row < 0) {
      problems.push_back("unknown parameter '" + name + "'" + not_a_parameter_hint(name));
      continue;
    }
    if (given[row]) {
      problems.push_back("parameter '" + name + "' given twice");
      continue;
    }
    given[row] = true;
    const auto& d = kTable<float>[row];
    // An f32 row travels as float32: the unit checks the rounded value (0.01 becomes
    // 0.0099999998, below a row minimum of 0.01), so the page checks the same number.
    const double sent =
        d.type == fw::unit::ParamType::f32 ? static_cast<double>(static_cast<float>(value)) : value;
    if (!fw::unit::value_in_range(d, sent)) {
      problems.push_back("parameter '" + name + "' = " + format_number(sent) +
                         " refused: outside [" + format_number(d.min) + ", " +
                         format_number(d.max) + "] " + d.unit +
                         (d.type == fw::unit::ParamType::i32 ? " (integer)" : ""));
      continue;
    }
    rows.emplace_back(static_cast<std::size_t>(row), sent);
  }
  if (!problems.empty()) return fail(nothing_written(problems));
  std::sort(rows.begin(), rows.end());
  std::string names;
  for (const auto& [row, value] : rows)
    names += (names.empty() ? "'" : ", '") + std::string(kTable<float>[row].name) + "'";

  // 2. The set as the unit would hold it: the rules that span rows, checked here with the
  // unit's own function, before the first write.
  std::vector<ParameterValue> current;
  std::string error;
  if (!read_parameters(current, &error)) return fail(error);
  Params before{};
  for (const ParameterValue& p : current) p.descriptor->set(before, p.value);
  Params after = before;
  for (const auto& [row, value] : rows) {
    const auto& d = kTable<float>[row];
    if (d.name == std::string("cycle_time") && value != current[row].value) {
      // The only cycle_time the unit accepts is the period its host ticks at, which is
      // therefore the present value (docs/plc.md "Who may write what").
      problems.push_back("parameter 'cycle_time' = " + format_number(value) +
                         " refused: this target ticks every " + format_number(current[row].value) +
                         " us and runs only at that period");
    }
    // A selector first writes its preset; the other values then override it (the
    // register map's order).
    if (d.apply_preset != nullptr) d.apply_preset(after, value);
  }
  for (const auto& [row, value] : rows) kTable<float>[row].set(after, value);
  if (!problems.empty()) return fail(nothing_written(problems));
  std::uint16_t statusword = 0;
  if (!read_input(kInputStatusword, 1, &statusword, &error)) return fail(error);
  if (controller_running(statusword)) {
    return fail("parameter " + names +
                " refused while enabled: parameters are writable only outside Operation "
                "enabled, Quick stop active and Fault reaction active (disable first)");
  }
  if (!fw::unit::parameters_valid(after)) {
    return fail("parameter " + names +
                ": in range, but the set breaks a cross-row rule (soft_limit_min < "
                "soft_limit_max, ssi_min_count < ssi_max_count) or the law's own rules (e.g. "
                "u_min < u_max); nothing written");
  }

  // 3. The runs: the rows given, and the whole block of a selector (its preset changes
  // the block, so an undo must write the block back).
  std::vector<bool> write = given;
  for (const auto& [row, value] : rows) {
    if (kTable<float>[row].apply_preset == nullptr) continue;
    for (std::size_t k = row; k < kRows && rows_adjacent(row, k); ++k) write[k] = true;
  }
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // first, last row
  constexpr std::size_t kRunRows = fw::unit::regs::kMaxWriteCount / 2;
  for (std::size_t k = 0; k < kRows; ++k) {
    if (!write[k]) continue;
    if (!runs.empty() && runs.back().second + 1 == k && k - runs.back().first < kRunRows &&
        rows_adjacent(runs.back().first, k)) {
      runs.back().second = k;
    } else {
      runs.emplace_back(k, k);
    }
  }
  const auto write_run = [&](const Params& set, std::pair<std::size_t, std::size_t> run,
                             std::string* why) {
    std::uint16_t regs[fw::unit::regs::kMaxWriteCount];
    for (std::size_t k = run.first; k <= run.second; ++k)
      fw::unit::encode_parameter(kTable<float>[k], set, regs + 2 * (k - run.first));
    return write_holding(row_address(run.first),
                         static_cast<std::uint16_t>(2 * (run.second - run.first + 1)), regs, why);
  };
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (write_run(after, runs[i], &error)) continue;
    const std::string where = "rows '" + std::string(kTable<float>[runs[i].first].name) + "' to '" +
                              kTable<float>[runs[i].second].name + "' (holding " +
                              std::to_string(row_address(runs[i].first)) + "-" +
                              std::to_string(row_address(runs[i].second) + 1) + ")";
    bool undone = true;
    for (std::size_t j = 0; j < i; ++j) undone = write_run(before, runs[j], nullptr) && undone;
    if (read_input(kInputStatusword, 1, &statusword, nullptr) && controller_running(statusword)) {
      return fail("parameter " + names +
                  " refused while enabled: parameters are writable only outside Operation "
                  "enabled, Quick stop active and Fault reaction active (disable first)" +
                  (undone ? "" : "; the rows written before could not be written back"));
    }
    return fail("the unit refused " + where + ": " + error +
                (undone ? "; the rows written before were written back: nothing changed"
                        : "; writing back the rows written before FAILED: read the set again"));
  }
  return done(runs.size() == 1 ? "written"
                               : "written (" + std::to_string(rows.size()) + " objects in " +
                                     std::to_string(runs.size()) + " requests)");
}

namespace {

// The objects some command of the CiA 402 master writes (the controlword, the set-point
// and its profile, the mode): the page's buttons own them. Found by stepping each
// command once from the defaults and seeing which objects it changed.
bool written_by_commands(const fw::unit::PlcObjectRow& row) {
  using fw::unit::DriveState;
  const PlcObjects start{};
  bool written = false;
  const auto probe = [&](auto command) {
    PlcObjects p = start;
    command(p);
    written = written || row.get(p) != row.get(start);
  };
  fw::unit::MasterSetPoint set_point;
  set_point.target_position_nm = 1;
  set_point.with_profile = true;
  set_point.profile_velocity_um_s = set_point.profile_acceleration_um_s2 =
      set_point.profile_deceleration_um_s2 = 1;
  for (int s = 0; s <= static_cast<int>(DriveState::fault); ++s) {
    const std::uint16_t statusword = fw::unit::state_bits(static_cast<DriveState>(s));
    fw::unit::Cia402Master master;
    probe([&](PlcObjects& p) { master.enable(statusword, p); });
    probe([&](PlcObjects& p) { master.disable(statusword, p); });
    probe([&](PlcObjects& p) { master.quick_stop(statusword, p); });
    probe([&](PlcObjects& p) { master.move(statusword, set_point, p); });
    probe([&](PlcObjects& p) { master.fault_reset(statusword, p); });
    for (const std::int16_t mode : {fw::unit::kModeCommissioning, fw::unit::kModeHoming,
                                    fw::unit::kModeRecords, fw::unit::kModeForce})
      probe([&](PlcObjects& p) { master.start_routine(mode, statusword, p); });
  }
  return written;
}

// The communication watchdog: the object whose value is the PlcObjects' watchdog_ms.
bool is_watchdog(const fw::unit::PlcObjectRow& row) {
  PlcObjects p{};
  p.watchdog_ms = 1;
  return row.get(p) == 1 && row.get(PlcObjects{}) != 1;
}

const fw::unit::PlcObjectRow* find_plc_row(const std::string& name) {
  for (const auto& row : fw::unit::kPlcObjects) {
    if (name == row.object.name) return &row;
  }
  return nullptr;
}

}  // namespace

bool plc_object_settable(const fw::unit::PlcObjectRow& row) {
  return row.object.min < row.object.max && !written_by_commands(row);
}

bool UnitLink::read_plc_table(std::vector<PlcObjectValue>& out, std::string* error) {
  PlcObjects plc;
  if (!read_plc_objects(plc, error)) return false;
  out.clear();
  for (const auto& row : fw::unit::kPlcObjects)
    out.push_back({&row, row.get(plc), plc_object_settable(row)});
  return true;
}

CommandResult UnitLink::write_plc_settings(
    const std::vector<std::pair<std::string, double>>& values) {
  if (values.empty()) return fail("no PLC object given");
  if (CommandResult r = locked_or_failed(); !r.ok) return r;
  PlcObjects plc;
  std::string error;
  if (!read_plc_objects(plc, &error)) return fail(error);
  PlcObjects next = plc;
  std::vector<std::string> problems;
  for (const auto& [name, value] : values) {
    const fw::unit::PlcObjectRow* row = find_plc_row(name);
    if (row == nullptr) {
      problems.push_back(
          "unknown PLC object '" + name + "'" +
          (find_row(name) >= 0 ? " (a parameter object: write it as a parameter)" : ""));
      continue;
    }
    const auto& o = row->object;
    if (!plc_object_settable(*row)) {
      problems.push_back("PLC object '" + name +
                         "' is written by the page's commands (enable, moves, halt, fault "
                         "reset), not set here");
      continue;
    }
    if (!std::isfinite(value) || value < o.min || value > o.max || std::trunc(value) != value) {
      problems.push_back("PLC object '" + name + "' = " + format_number(value) +
                         " refused: an integer in [" + format_number(o.min) + ", " +
                         format_number(o.max) + "] " + o.unit);
      continue;
    }
    if (is_watchdog(*row) && value != 0) {
      // Armed, it hands the unit to a PLC and locks the page out (docs/operating-window.md
      // "PLC lock-out"); the page would lock itself out with nobody to feed it.
      problems.push_back("PLC object '" + name + "' = " + format_number(value) +
                         " refused: the page writes only 0 (off); a PLC arms the watchdog, "
                         "which locks the page out");
      continue;
    }
    row->set(next, value);
  }
  if (!problems.empty()) return fail(nothing_written(problems));
  if (!write_plc_objects(plc, next, &error))
    return fail("PLC objects refused by the unit: " + error);
  return done("written");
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
