#pragma once
// The operating window's commands, as register transactions through the same mailbox
// the Modbus server uses (gateway.transact): the unit's own checks apply, and a PLC and
// the page see one state. Every call blocks its (web) thread for a few control ticks at
// most; none runs on the tick thread.
//
// PLC lock-out: a PLC that arms the communication watchdog (holding 16 != 0) is in
// control; every command that writes to the unit is then refused (docs/operating-window.md).
#include <cstdint>
#include <string>
#include <vector>

#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/cia402_master.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "io/modbus/register_mailbox.hpp"

namespace servopneu::io::web {

struct CommandResult {
  bool ok = false;
  std::string message;  // what happened, or why not, for the page
};

struct ParameterValue {
  std::size_t row = 0;
  std::uint16_t address = 0;
  const fw::unit::ParamDescriptor<fw::unit::UnitParameters<float>>* descriptor = nullptr;
  double value = 0;
};

// A PLC object (holding 0-16, kPlcObjects) as the unit holds it.
struct PlcObjectValue {
  const fw::unit::PlcObjectRow* row = nullptr;
  double value = 0;
  bool settable = false;  // plc_object_settable
};

// Whether the page sets the object itself (a position window, a timeout, the watchdog):
// a range of more than one value and no command of the CiA 402 master writes it (the
// controlword, the set-point and its profile, the mode belong to the page's commands).
bool plc_object_settable(const fw::unit::PlcObjectRow& row);

// One entry of the unit's fault history (input fault_history block, docs/plc.md).
struct FaultEntry {
  std::uint16_t code = 0;
  std::uint32_t cycle = 0;
  std::uint32_t time_ms = 0;  // since the unit's power-up
};

// The commissioning routine as the unit reports it (every input object of the
// commissioning block, with its description) and the axis model it writes (the parameter
// objects of the holding commissioning block).
struct CommissioningView {
  std::vector<std::pair<fw::dictionary::ObjectInfo, double>> report;
  std::vector<ParameterValue> model;
};

class UnitLink {
 public:
  explicit UnitLink(modbus::RegisterMailbox& mailbox) : mailbox_(mailbox) {}

  CommandResult enable();
  CommandResult disable();
  CommandResult fault_reset();
  // Absolute (metres) or relative; velocity 0 = the unit's maximum.
  CommandResult go_to(double position_m, bool relative, double velocity_m_s);
  // Runs towards the software limit in `direction` (+1/-1) until jog_stop().
  CommandResult jog_start(int direction, double velocity_m_s);
  CommandResult jog_stop();
  CommandResult halt(bool on);

  // Whether a PLC has locked the page out (holding 16 != 0); false with `error` set when
  // the unit did not answer.
  bool locked_out(std::string* error);

  bool read_parameters(std::vector<ParameterValue>& out, std::string* error);
  // The fault history, newest first (only the filled entries); `count` is every fault the
  // unit latched since power-up. A read of input registers, which feeds no watchdog.
  bool read_fault_history(std::vector<FaultEntry>& out, std::uint32_t& count, std::string* error);
  // Writes the named rows as one set, all or nothing: every row is checked first (name,
  // range, given once; then the rules across rows with the unit's own check), nothing is
  // written when one fails and the reply names each failing row and what is allowed.
  // Rows of several blocks take one request per run of adjacent objects; a run the unit
  // refuses has the runs before it written back.
  CommandResult write_parameters(const std::vector<std::pair<std::string, double>>& values);
  // The PLC objects (holding 0-16) with their values.
  bool read_plc_table(std::vector<PlcObjectValue>& out, std::string* error);
  // Writes settable PLC objects (plc_object_settable) in one request, all or nothing; the
  // watchdog only to 0 (a PLC arms it, which locks the page out).
  CommandResult write_plc_settings(const std::vector<std::pair<std::string, double>>& values);
  // Starts the commissioning routine (the CiA 402 master's `commission`: mode -1, enable
  // if needed, controlword bit 4's edge); returns once it runs, or why it did not start.
  CommandResult commission();
  // Homing (mode 6) with the unit's homing objects (method, speed; docs/plc.md "Homing"),
  // and record select (mode -2): record_number (1-64) to holding 17, then the same start.
  // Each returns once the routine runs (or bit 12 answered), or why it did not start.
  CommandResult home();
  CommandResult start_record(int record_number);
  // Force mode (mode -3): the approach position to holding 2, then the same start; the
  // unit presses with force.target once there (docs/plc.md "Force mode").
  CommandResult press(double approach_m);
  bool read_commissioning(CommissioningView& out, std::string* error);
  // Holding 100 = 1: the unit's present set to its store (`serve --params FILE`); waits
  // for the store's verdict (a file write and fsync: up to about 2 s).
  CommandResult save_parameters();

 private:
  static constexpr std::uint16_t kInputStatusword = 0;  // input 0, fixed (docs/plc.md)
  CommandResult locked_or_failed();
  // What a routine's start writes besides the mode: record select's record number
  // (holding 17), force mode's approach position (holding 2).
  struct RoutineStart {
    std::uint16_t record_number = 0;
    std::int32_t approach_nm = 0;
  };
  // A routine mode (commissioning, homing, records, force): the CiA 402 master's
  // start_routine.
  CommandResult start_routine(std::int16_t mode, RoutineStart start);
  // One register request through the mailbox, as the page's origin: `values` written
  // (write requests), `out` filled (read requests); the unit's exception as text in `error`.
  bool transact(modbus::RequestKind kind, std::uint16_t address, std::uint16_t count,
                const std::uint16_t* values, std::uint16_t* out, std::string* error);
  bool read_holding(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                    std::string* error);
  bool read_input(std::uint16_t address, std::uint16_t count, std::uint16_t* out,
                  std::string* error);
  bool write_holding(std::uint16_t address, std::uint16_t count, const std::uint16_t* values,
                     std::string* error);
  // The PLC objects (holding 0-16) as the unit holds them.
  bool read_plc_objects(fw::unit::PlcObjects& plc, std::string* error);
  // Writes the objects `after` changes from `before`, in one request.
  bool write_plc_objects(const fw::unit::PlcObjects& before, const fw::unit::PlcObjects& after,
                         std::string* error);
  // A command the unit did not finish: the master's bit (4, or 7 for a fault reset) goes
  // low again, so that the next command starts from a clean controlword.
  void release_command_bits(fw::unit::Cia402Master& master, const fw::unit::PlcObjects& plc);
  // Steps a command of the CiA 402 master (firmware/unit/plc/cia402_master.hpp) once per
  // tick on the unit's statusword, writing what each step changes, until it is done or
  // refused or 50 ticks have passed (progress still busy); false when a request failed.
  template <typename Step>
  bool drive(Step step, fw::unit::PlcObjects& plc, fw::unit::MasterProgress& progress, int& steps,
             std::string* error);
  CommandResult set_point(std::int32_t target_nm, bool relative, double velocity_m_s);

  modbus::RegisterMailbox& mailbox_;
};

const char* exception_text(fw::unit::ModbusException e);
const char* drive_state_name(fw::unit::DriveState state);
const char* error_code_text(fw::unit::ErrorCode code);

}  // namespace servopneu::io::web
