#pragma once
// The positioning unit: one object that runs the whole 2 ms tick as seven stages in a
// fixed order (tick() below):
//   sense      the tick's time, position sensor and pressures (drivers)
//   estimate   position, velocity and acceleration
//   supervise  the monitors, then the CiA 402 state machine
//   plan       the Profile Position demand, following error and exact stop against it
//   control    the law, NaN guard and valve limits
//   actuate    the safe state, then the DAC
//   publish    the snapshot (every signal of the tick, for registers, trace and page)
// and holds the PLC objects and parameters that the register map reads and writes.
// In mode of operation -1 (commissioning, docs/commissioning.md) the commissioning
// routine drives the valve instead of the law: started by a rising edge of controlword
// bit 4 in Operation enabled, aborted by halt, quick stop, disable and every fault; its
// result becomes the axis model. Homing (mode 6, firmware/unit/homing.hpp) and record
// select (mode -2, firmware/unit/records.hpp) and force mode (mode -3,
// firmware/unit/force_mode.hpp: an approach, then a force held by the force loop from the
// chamber pressures instead of the position law) are described in docs/plc.md.
// Fixed-size state, no heap, no exceptions: the same object runs offline, in the
// real-time twin and on a board.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "firmware/commissioning/commissioning.hpp"
#include "firmware/commissioning/commissioning_objects.hpp"
#include "firmware/control/control_input.hpp"
#include "firmware/control/force_control.hpp"
#include "firmware/control/law_bank.hpp"
#include "firmware/hal.hpp"
#include "firmware/unit/axis_io.hpp"
#include "firmware/unit/demand_channel.hpp"
#include "firmware/unit/force_mode.hpp"
#include "firmware/unit/homing.hpp"
#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/parameters/parameter_store.hpp"
#include "firmware/unit/parameters/unit_parameters.hpp"
#include "firmware/unit/plc/cia402.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "firmware/unit/plc/profile_position.hpp"
#include "firmware/unit/plc/register_map.hpp"
#include "firmware/unit/records.hpp"
#include "firmware/unit/supervision/error_code.hpp"
#include "firmware/unit/supervision/fault_history.hpp"
#include "firmware/unit/supervision/monitors.hpp"
#include "firmware/unit/supervision/tick_timing.hpp"
#include "firmware/unit/unit_snapshot.hpp"

namespace servopneu::fw::unit {

// Law: control::LawBank (configured from UnitParameters::law_kind and ::law), or any other
// ControlLaw, which then keeps its own parameters (tests use a plain PID).
template <typename Real = float, ControlLaw<Real> Law = control::LawBank<Real>>
class PositioningUnit {
 public:
  using real_type = Real;

  PositioningUnit() { apply_parameters(UnitParameters<Real>{}); }

  // ---- the tick ---------------------------------------------------------------------------
  // Seven stages in a fixed order; each reads what the ones before it left in the snapshot
  // and in the tick's context, so the order is the data path of one tick.
  void tick(Hal& hal) {
    TickContext t;
    sense(hal, t);
    estimate(t);
    supervise(t);
    plan(t);
    control(t);
    actuate(hal, t);
    publish(hal, t);
  }

  const UnitSnapshot<Real>& snapshot() const { return s_; }
  // Every latched fault, newest first (input fault_history block); a fault reset keeps it.
  const FaultHistory& fault_history() const { return faults_; }
  // The commissioning routine's state, phase, progress, error and figures (input 600-).
  const commissioning::CommissioningReport<Real>& commissioning() const { return report_; }
  // The movement test's last installation fault, none once a movement test has passed:
  // while set, entering Operation enabled in any mode but commissioning faults with it.
  ErrorCode installation_fault() const { return installation_fault_; }
  // Homing's last run and whether the position frame is referenced (mode 6).
  const Homing<Real>& homing() const { return homing_; }
  // The record-select mode's chain (mode -2): status and the record under way.
  const RecordSequencer& records() const { return records_; }
  // Force mode's press (mode -3): status, set value, travel since the press began.
  const ForceMode<Real>& force() const { return force_; }
  DriveState state() const { return sm_.state(); }
  // The law object, for its own signals (terms, surface) in a trace, and for tests.
  Law& law() { return law_; }
  const Law& law() const { return law_; }

  // ---- what the register map uses ---------------------------------------------------------
  const PlcObjects& plc() const { return plc_; }
  void set_plc(const PlcObjects& plc) { plc_ = plc; }
  const UnitParameters<Real>& parameters() const { return params_; }
  // Writes that change controller parameters are refused while the loop runs.
  bool parameters_writable() const {
    const DriveState st = sm_.state();
    return !controller_active(st) && st != DriveState::fault_reaction_active;
  }
  bool set_parameters(const UnitParameters<Real>& p) {
    if (!parameters_writable() || !parameters_valid(p) || p.unit.cycle_us != tick_period_us_) {
      return false;
    }
    apply_parameters(p);
    parameter_error_ = false;
    return true;
  }
  void note_valid_request() { watchdog_.note_request(); }

  // The period the host really ticks the unit at (its timer, the real-time loop, the
  // offline step), 2 ms unless the host says otherwise. The unit integrates its demand,
  // estimator and law on cycle_time, so a cycle_time the host does not tick at is refused
  // rather than run 50x too fast (docs/plc.md, row cycle_time). False when out of range.
  bool set_tick_period_us(std::uint32_t period_us) {
    UnitParameters<Real> next = params_;
    next.unit.cycle_us = period_us;
    if (!parameters_writable() || !parameters_valid(next)) return false;
    tick_period_us_ = period_us;
    params_.unit.cycle_us = period_us;
    io_.configure_actuator(params_.actuator.onoff, period_us);  // the pulses count in ticks
    return true;
  }
  std::uint32_t tick_period_us() const { return tick_period_us_; }

  // ---- persistence ------------------------------------------------------------------------
  // Holding 100 requests a store operation; the host (or board main loop) performs it
  // outside the tick and reports back, so the tick never waits on flash or a file.
  void request_parameter_command(ParameterCommand command) {
    if (command == ParameterCommand::factory_defaults) {
      UnitParameters<Real> defaults{};
      defaults.unit.cycle_us = tick_period_us_;  // the host's tick is no parameter to reset
      const bool ok = set_parameters(defaults);
      command_status_ =
          ok ? param_status::idle_ok : static_cast<std::uint16_t>(param_status::failed | 3u);
      return;
    }
    pending_command_ = command;
    command_status_ =
        static_cast<std::uint16_t>(param_status::pending | static_cast<std::uint16_t>(command));
  }
  std::uint16_t parameter_command_status() const { return command_status_; }
  ParameterCommand take_parameter_command() {
    const ParameterCommand c = pending_command_;
    pending_command_ = ParameterCommand::none;
    return c;
  }
  void finish_parameter_command(ParameterCommand command, bool ok) {
    command_status_ =
        ok ? param_status::idle_ok
           : static_cast<std::uint16_t>(param_status::failed | static_cast<std::uint16_t>(command));
  }

  std::size_t save_parameter_blob(std::uint8_t* out, std::size_t capacity) const {
    return serialize_parameters(params_, out, capacity);
  }
  // A blob that is damaged, of another layout or out of range leaves the parameters as
  // they are and raises the parameter error (0x6320) until a valid set is applied.
  bool load_parameter_blob(const std::uint8_t* data, std::size_t size) {
    if (!parameters_writable()) return false;
    UnitParameters<Real> next = params_;
    if (deserialize_parameters(data, size, next) != BlobStatus::ok) {
      parameter_error_ = true;
      raise(ErrorCode::parameter_error);
      return false;
    }
    return set_parameters(next);
  }
  // Boot: nothing stored keeps the defaults without an error.
  bool load_parameters(ParameterStore& store) {
    std::uint8_t blob[kParameterBlobSize<Real>];
    std::size_t size = 0;
    if (!store.load(blob, sizeof blob, size)) return false;
    return load_parameter_blob(blob, size);
  }
  bool save_parameters(ParameterStore& store) const {
    std::uint8_t blob[kParameterBlobSize<Real>];
    const std::size_t size = save_parameter_blob(blob, sizeof blob);
    return size != 0 && store.save(blob, size);
  }

  static constexpr std::size_t kBlobSize = kParameterBlobSize<Real>;

 private:
  // What one tick's stages hand to each other; it lives for one tick only.
  struct TickContext {
    std::uint32_t elapsed_us = 0;
    Real dt_s = 0;
    AxisReading<Real> reading{};
    bool estimate_finite = true;
    bool monitor_warning = false;  // statusword bit 7
    DriveState state = DriveState::not_ready_to_switch_on;
    bool halted = false;
    bool move_done = false;
    Real u = 0;  // valve command for the DAC
  };

  // 1 sense: the tick's time, the position sensor and the chamber pressures.
  void sense(Hal& hal, TickContext& t) {
    t.elapsed_us =
        timer_.start(hal.micros(), params_.unit.cycle_us, params_.unit.deadline_tolerance_us);
    t.dt_s = static_cast<Real>(params_.unit.cycle_us) * Real(1e-6);
    s_.cycle += 1;
    s_.time_us = hal.micros();
    // Unsigned difference: the count since power-up survives micros() wrapping (71 min).
    uptime_us_ += s_.time_us - last_time_us_;
    last_time_us_ = s_.time_us;
    t.reading = io_.read(hal, params_.unit);
    s_.has_pressures = t.reading.has_pressures;
    s_.pa_meas_pa = t.reading.pa_pa;
    s_.pb_meas_pa = t.reading.pb_pa;
    s_.force_n =
        t.reading.has_pressures
            ? control::pressure_force_n(params_.axis_model.model, t.reading.pa_pa, t.reading.pb_pa)
            : Real(0);
    // Homing moved the frame by home_shift_nm_ (the sensor's own reading is unchanged).
    if (t.reading.position_valid)
      s_.x_meas_m = t.reading.position_m + static_cast<Real>(home_shift_nm_) * Real(1e-9);
  }

  // 2 estimate, in every state, so that it is settled when the loop closes.
  void estimate(TickContext& t) {
    if (!estimator_primed_ && t.reading.position_valid) {
      estimator_.reset(s_.x_meas_m);
      sensor_monitor_.rebase(t.reading.monitor);
      estimator_primed_ = true;
    }
    const auto est = estimator_.update(s_.x_meas_m, t.dt_s);
    t.estimate_finite = finite(est.y_m) && finite(est.v_m_s) && finite(est.a_m_s2);
    s_.y_est_m = t.estimate_finite ? est.y_m : s_.x_meas_m;
    s_.v_est_m_s = t.estimate_finite ? est.v_m_s : Real(0);
    s_.a_est_m_s2 = t.estimate_finite ? est.a_m_s2 : Real(0);
    // A NaN must not survive in the estimator's state either.
    if (!t.estimate_finite) estimator_.reset(s_.x_meas_m);
  }

  // 3 supervise: the monitors, then the CiA 402 state machine on their verdict.
  void supervise(TickContext& t) {
    const AxisReading<Real>& reading = t.reading;
    const std::uint32_t elapsed_us = t.elapsed_us;
    const DriveState before = sm_.state();
    const bool running = controller_active(before) || braking_fault_reaction();
    const MonitorResult sensor = sensor_monitor_.update(
        reading.monitor, running && std::fabs(s_.u) >= params_.unit.frozen_valve_threshold,
        elapsed_us,
        {params_.unit.illegal_transitions_max, params_.unit.ssi_bad_frames_max,
         ms_to_us(params_.unit.frozen_time_ms)});
    const MonitorResult pressure = pressure_monitor_.update(
        running, reading.has_pressures, reading.pa_pa, reading.pb_pa, params_.unit.supply_min_pa,
        ms_to_us(params_.unit.supply_low_time_ms), elapsed_us);
    const MonitorResult watchdog = watchdog_.update(before == DriveState::operation_enabled,
                                                    ms_to_us(plc_.watchdog_ms), elapsed_us);
    const MonitorResult plausibility = plausibility_monitor_.update(
        reading.position_valid, reading.position_m, static_cast<Real>(elapsed_us) * Real(1e-6),
        static_cast<Real>(resolution_nm_x32(params_.unit.sensor)) * Real(1e-9 / 32.0));
    if (sensor.trip || plausibility.trip) {
      raise(ErrorCode::position_sensor);
      homing_.forget();  // counts may have been lost: the reference with them
    }
    if (pressure.trip) raise(ErrorCode::supply_pressure_low);
    if (watchdog.trip) raise(ErrorCode::communication_watchdog);
    if (!t.estimate_finite) raise(ErrorCode::internal_software);
    if (refuse_enable(before)) raise(installation_fault_);
    t.monitor_warning = sensor.warning || pressure.warning;
    typename Cia402StateMachine::Inputs in;
    in.controlword = plc_.controlword;
    in.initialised = estimator_primed_ && !parameter_error_;
    in.fault_detected = new_fault_;
    in.fault_cause_present = sensor.cause_present || plausibility.cause_present || parameter_error_;
    in.fault_reaction_done = !braking_fault_reaction() || demand_.stopped();
    in.quick_stop_done = demand_.stopped();
    in.quick_stop_stays = params_.unit.quick_stop_option == QuickStopOption::ramp_then_stay;
    t.state = sm_.step(in);
    new_fault_ = false;
    on_transition(before, t.state);
  }

  // 4 plan: the Profile Position demand for this tick, then what is judged against it
  // (the following error and the exact stop need this tick's demand, so they run here).
  void plan(TickContext& t) {
    const DriveState state = t.state;
    t.halted = (plc_.controlword & cw::halt) != 0;
    const bool commissioning_mode = plc_.mode_of_operation == kModeCommissioning;
    if (state == DriveState::operation_enabled && mode_before_ != plc_.mode_of_operation) {
      // A mode change while enabled: the routine, a homing run and a record chain stop,
      // the new mode starts from here.
      routine_.abort();
      homing_.abort();
      records_.abort();
      force_.abort();
      if (!commissioning_mode) hold_here();
    }
    mode_before_ = plc_.mode_of_operation;
    const bool start_bit = (plc_.controlword & cw::new_set_point) != 0;
    const bool start_edge = start_bit && !start_bit_before_;
    if (state == DriveState::operation_enabled && commissioning_mode) {
      if (t.halted) routine_.abort();
      if (start_bit && !start_bit_before_ && !t.halted &&
          routine_.status() != commissioning::CommissioningStatus::running) {
        routine_.start(commissioning_config());
      }
    }
    const bool start_fell = !start_bit && start_bit_before_;
    start_bit_before_ = start_bit;  // a bit held high while enabling starts nothing
    if (state == DriveState::operation_enabled && !commissioning_mode) {
      if (t.halted && !was_halted_) demand_.brake(max_deceleration());
      if (plc_.mode_of_operation == kModeHoming) {
        plan_homing(t, start_edge, start_fell);
      } else if (plc_.mode_of_operation == kModeRecords) {
        plan_records_start(t, start_edge, start_bit);
      } else if (plc_.mode_of_operation == kModeForce) {
        plan_force(t, start_edge, start_bit);
      } else if (start_edge && (plc_.controlword & cw::relative) == 0 && homing_blocks()) {
        raise(ErrorCode::homing_required);  // the set-point is not taken
      } else {
        const bool changed =
            pp_.step(plc_.controlword, move_request(), limits(), demand_.arrived());
        if (!t.halted && (changed || was_halted_)) start_move(pp_.active());
        t.move_done = !t.halted && demand_.arrived() && !pp_.has_buffered();
      }
    }
    was_halted_ = t.halted && state == DriveState::operation_enabled;
    // While pressing the force loop drives and the demand stays with the piston, so the
    // position law takes over where the press ends.
    if (law_drives(state) && !force_.pressing()) {
      demand_.update(t.dt_s);
    } else {
      demand_.hold(s_.y_est_m);
    }
    const auto d = demand_.demand();
    s_.y_d_m = d.y_m;
    s_.y_d_dot_m_s = d.v_m_s;
    s_.y_d_ddot_m_s2 = d.a_m_s2;
    s_.e_m = d.y_m - s_.y_est_m;
    s_.e_dot_m_s = d.v_m_s - s_.v_est_m_s;
    s_.e_ddot_m_s2 = d.a_m_s2 - s_.a_est_m_s2;

    // Searching for a fixed stop, the demand runs ahead of the blocked piston on purpose
    // (the search has its own bound, homing.travel).
    const bool searching = homing_.running() && plc_.mode_of_operation == kModeHoming;
    const MonitorResult following = following_monitor_.update(
        law_drives(state) && !braking_fault_reaction() && !searching, s_.e_m,
        plc_.following_error_window_nm, ms_to_us(plc_.following_error_timeout_ms), t.elapsed_us);
    if (following.trip) {
      following_error_latched_ = true;
      raise(ErrorCode::following_error);
    }
    t.monitor_warning = t.monitor_warning || following.warning;
    const Real target_m = nm_to_m(pp_.active().target_nm);
    // The window is inclusive. In float the two positions carry their rounding (some
    // 15 nm each at 0.2 m), which judged a reading exactly one count off as outside the
    // one-count window for about a quarter of the targets: bit 10 never rose there.
    const Real rounding_nm = Real(4e9) * std::numeric_limits<Real>::epsilon() *
                             (std::fabs(target_m) + std::fabs(s_.y_est_m));
    const bool in_window = std::fabs(target_m - s_.y_est_m) * Real(1e9) <=
                           static_cast<Real>(plc_.position_window_nm) + rounding_nm;
    // The law's hold is needed for the rise only: once up, bit 10 stays while in the window.
    const bool settled = target_reached_ || law_holds_target();
    const bool reached = window_timer_.update(t.move_done && in_window && settled, t.elapsed_us,
                                              ms_to_us(plc_.position_window_time_ms));
    target_reached_ =
        state == DriveState::operation_enabled && (t.halted ? demand_.stopped() : reached);
    at_rest_ = rest_timer_.update(std::fabs(s_.v_est_m_s) <= kRestSpeed_m_s, t.elapsed_us,
                                  ms_to_us(plc_.position_window_time_ms));
    // The chain hands over on this tick's target reached, so the next record's move starts
    // from the next tick on.
    if (state == DriveState::operation_enabled && plc_.mode_of_operation == kModeRecords &&
        !t.halted) {
      // A force record's "motion complete" is force reached.
      const bool record_reached = force_.active() ? force_.reached() : target_reached_;
      const PositionRecord* next =
          records_.update(params_.records, record_reached, m_to_nm(s_.y_est_m), t.elapsed_us);
      if (next != nullptr) start_record(*next);
    }
    // Beyond the permitted stroke the position law stops the piston; at rest (or after
    // kStrokeStopMaxUs, or when the drive leaves Operation enabled) the fault follows.
    if (stroke_stopping_) {
      stroke_stop_us_ += t.elapsed_us;
      if (at_rest_ || stroke_stop_us_ >= kStrokeStopMaxUs ||
          state != DriveState::operation_enabled) {
        stroke_stopping_ = false;
        raise(ErrorCode::force_stroke_exceeded);
      }
    }
    // The approach has arrived (target reached): the press begins on the force there.
    if (state == DriveState::operation_enabled && force_.approaching() && target_reached_ &&
        !t.halted)
      force_.begin_press(s_.y_est_m, s_.force_n);
  }

  // Whether the position law holds the target (UnitConfig::target_reached_on_hold): the
  // product law's end-game in its hold, as of the last tick's control, where the window is
  // at most kHoldGateCounts of the law's counts (there its outer readings are ones the law
  // still works on); with a finer sensor the window spans many counts and the law's hold on
  // one of them is far stricter than the PLC's window (the fine encoder: bit 10 never rose).
  // Any other law, a wider window, or the option off: true (the window alone).
  bool law_holds_target() const {
    if constexpr (requires(const Law& law) {
                    law.selected();
                    law.product_smc().signals().holding;
                  }) {
      const auto& endgame = params_.law.product_smc.endgame;
      const bool coarse_window = static_cast<Real>(plc_.position_window_nm) <=
                                 kHoldGateCounts * endgame.count_m * Real(1e9);
      if (params_.unit.target_reached_on_hold && coarse_window &&
          law_.selected() == control::LawKind::product_smc && endgame.enabled)
        return law_.product_smc().signals().holding;
    }
    return true;
  }
  // The widest window, in the law's counts, for which bit 10 waits for the law's hold.
  static constexpr Real kHoldGateCounts = Real(2.01);

  // 5 control: the law, guarded against NaN and limited to the valve range.
  void control(TickContext& t) {
    t.u = params_.unit.safe_valve_command;
    s_.u_law = 0;
    if (new_fault_) sm_.enter_fault_reaction();
    // Every fault (raised in this tick or standing), disable and quick stop end the routine
    // before anything could step it.
    if (new_fault_ || sm_.state() != DriveState::operation_enabled) {
      routine_.abort();
      homing_.abort();
      records_.abort();
      force_.abort();
    }
    if (commissioning_drives(sm_.state())) {
      t.u = commission_step(t);
    } else if (force_.pressing()) {
      t.u = press_step(t);
    } else if (law_drives(sm_.state())) {
      const ControlInput<Real> ci = control_input(t.dt_s, t.reading);
      s_.u_law = law_.update(ci);
      if (!finite(s_.u_law) || !finite(s_.e_m) || !finite(s_.e_dot_m_s) ||
          !finite(s_.e_ddot_m_s2)) {
        raise(ErrorCode::internal_software);
        sm_.enter_fault_reaction();
      } else {
        const bool searching = homing_.running() && plc_.mode_of_operation == kModeHoming;
        const Real lim = searching ? std::fmin(params_.unit.valve_limit,
                                               static_cast<Real>(params_.homing.stop_command))
                                   : params_.unit.valve_limit;
        t.u = s_.u_law > lim ? lim : (s_.u_law < -lim ? -lim : s_.u_law);
        if (searching) search_step(t);
      }
    }
  }

  // 6 actuate: the safe state wins (any state that does not run the controller or the
  // routine gets the safe command, including a fault raised in this very tick), then the
  // actuator the unit is configured for (actuator_kind): the DAC, or the on/off valves'
  // pulses (a safe state starts its own period at once); the other one is held closed.
  void actuate(Hal& hal, TickContext& t) {
    const bool safe = !(law_drives(sm_.state()) || commissioning_drives(sm_.state()));
    if (safe) t.u = params_.unit.safe_valve_command;
    new_fault_ = false;
    s_.u = t.u;
    if (params_.actuator.kind == drivers::ActuatorKind::onoff) {
      const auto& m = params_.axis_model.model;
      s_.onoff_mask = io_.write_onoff(hal, t.u, safe, t.reading, m.supply_pa, m.atmospheric_pa);
      s_.dac_code = io_.write_valve(hal, Real(0));
    } else {
      s_.onoff_mask = drivers::onoff::hold;
      hal.write_onoff_valves(drivers::onoff::hold);
      s_.dac_code = io_.write_valve(hal, t.u);
    }
    s_.valve_mv = io_.valve_millivolts(s_.dac_code);
  }

  // 7 publish: the PLC's view of the tick (statusword, integer position objects) and the
  // tick's timing, completing the snapshot the registers, trace and page read.
  void publish(Hal& hal, const TickContext& t) {
    publish_commissioning();
    s_.state = sm_.state();
    s_.error_code = error_code_;
    s_.statusword = statusword(t.monitor_warning);
    s_.position_nm = m_to_nm(s_.y_est_m);
    s_.velocity_um_s = m_to_nm(s_.v_est_m_s / Real(1000));
    s_.following_error_nm = m_to_nm(s_.e_m);
    s_.target_nm = pp_.active().target_nm;
    s_.force_reference_n = force_.pressing() ? force_.reference_n() : Real(0);
    s_.force_status = static_cast<std::uint16_t>(force_.status());
    s_.force_stroke_nm = m_to_nm(force_.stroke_m());
    timer_.finish(hal.micros());
    s_.timing = timer_.timing();
  }

  static bool finite(Real x) { return std::isfinite(x); }
  static Real nm_to_m(std::int32_t nm) { return static_cast<Real>(nm) * Real(1e-9); }
  static std::int32_t m_to_nm(Real m) {
    const Real nm = std::round(m * Real(1e9));
    if (!(nm == nm)) return 0;
    if (nm >= Real(2147483520)) return 2147483647;  // largest float below 2^31
    if (nm <= Real(-2147483520)) return -2147483647 - 1;
    return static_cast<std::int32_t>(nm);
  }
  static Real um_to_m(std::uint32_t um) { return static_cast<Real>(um) * Real(1e-6); }

  void apply_parameters(const UnitParameters<Real>& p) {
    params_ = p;
    params_.law.product_smc.model = p.axis_model.model;
    // The creep's schedule by the valve's force rate is for the proportional valve only
    // (smc_creep_schedule.hpp).
    params_.law.product_smc.creep_schedule.pulsed_actuator =
        p.actuator.kind == drivers::ActuatorKind::onoff;
    estimator_.configure(p.estimator);
    estimator_primed_ = false;
    io_.configure(p.valve, p.ssi);
    io_.configure_actuator(p.actuator.onoff, p.unit.cycle_us);
    demand_.configure(p.motion);
    if constexpr (requires(Law & law) {
                    law.params() = p.law;
                    law.select(p.law_kind);
                  }) {
      law_.params() = params_.law;
      law_.select(p.law_kind);
    }
  }

  // Latches the first error code; later ones while the fault stands do not overwrite it.
  // A fault that needs the immediate safe state ends a braking reaction in progress.
  void raise(ErrorCode code) {
    const DriveState st = sm_.state();
    if (reaction_for(code) == FaultReaction::immediate_safe_state) braking_started_ = false;
    if (st == DriveState::fault || st == DriveState::fault_reaction_active) return;
    if (new_fault_) return;
    error_code_ = code;
    reaction_ = reaction_for(code);
    new_fault_ = true;
    faults_.record(code, s_.cycle, static_cast<std::uint32_t>(uptime_us_ / 1000));
  }

  bool braking_fault_reaction() const {
    return sm_.state() == DriveState::fault_reaction_active &&
           reaction_ == FaultReaction::quick_stop_then_safe_state && braking_started_;
  }

  void on_transition(DriveState from, DriveState to) {
    if (from == to) return;
    if (to == DriveState::operation_enabled) {
      hold_here();
      watchdog_.reset();
      pressure_monitor_.reset();
    }
    if (to == DriveState::quick_stop_active) demand_.brake(quick_stop_deceleration());
    if (to == DriveState::fault_reaction_active) {
      braking_started_ = reaction_ == FaultReaction::quick_stop_then_safe_state &&
                         controller_active(from) && plc_.mode_of_operation != kModeCommissioning;
      if (braking_started_) demand_.brake(quick_stop_deceleration());
    }
    if (to == DriveState::fault) braking_started_ = false;
    if (from == DriveState::fault && to == DriveState::switch_on_disabled) {
      error_code_ = ErrorCode::none;
      following_error_latched_ = false;
      estimator_primed_ = false;  // re-prime: the sensor may have been replaced or re-read
    }
    if (!controller_active(to) && !braking_started_) law_.reset();
  }

  // Profile Position from the present position; a fresh law sees no stale integrator.
  void hold_here() {
    const std::int32_t here = m_to_nm(s_.y_est_m);
    pp_.hold(here, plc_.controlword);
    demand_.hold(s_.y_est_m);
    law_.reset();
    following_monitor_.reset();
    window_timer_.reset();
    following_error_latched_ = false;
  }

  // ---- homing (mode 6) and record select (mode -2) ---------------------------------------
  // Absolute moves wait for a home (homing.required = 1 and not homed yet).
  bool homing_blocks() const { return params_.homing.required != 0 && !homing_.homed(); }

  // Bit 4's rising edge starts homing, its falling edge (or halt) interrupts it (CiA 402).
  void plan_homing(TickContext& t, bool start_edge, bool start_fell) {
    if (homing_.running() && (t.halted || start_fell)) {
      homing_.abort();
      if (!t.halted) demand_.brake(homing_deceleration());
    } else if (start_edge && !t.halted && !homing_.running()) {
      if (params_.homing.method == kHomingCurrentPosition) {
        set_home();
      } else {
        MoveProfile<Real> profile;
        profile.v_max_m_s =
            um_to_m(static_cast<std::uint32_t>(params_.homing.search_velocity_um_s));
        profile.a_max_m_s2 = homing_deceleration();
        profile.d_max_m_s2 = profile.a_max_m_s2;
        demand_.move_to(homing_.start_search(params_.homing, s_.y_est_m), profile);
        window_timer_.reset();
      }
    }
    t.move_done = !t.halted && demand_.arrived();
  }
  Real homing_deceleration() const {
    return um_to_m(static_cast<std::uint32_t>(params_.homing.acceleration_um_s2));
  }

  // One tick of the fixed-stop search, after the law: at the stop the home is set, past
  // the permitted travel (or no stop before the far target) the demand brakes.
  void search_step(const TickContext& t) {
    const HomingStatus status = homing_.update_search(s_.y_est_m, s_.v_est_m_s, s_.y_d_m, s_.u_law,
                                                      demand_.arrived(), t.elapsed_us);
    if (status == HomingStatus::attained) set_home();
    if (status == HomingStatus::error) demand_.brake(homing_deceleration());
  }

  // position := homing offset here: the frame moves, the estimator and the demand follow
  // at once (no jump for the law or the following error), Profile Position holds here.
  void set_home() {
    const std::int64_t here_nm = m_to_nm(s_.x_meas_m);
    home_shift_nm_ += std::int64_t{params_.homing.offset_nm} - here_nm;
    s_.x_meas_m = nm_to_m(params_.homing.offset_nm);
    estimator_.reset(s_.x_meas_m);
    s_.y_est_m = s_.x_meas_m;
    s_.v_est_m_s = 0;
    s_.a_est_m_s2 = 0;
    hold_here();
    homing_.attain_here();
  }

  // Bit 4's rising edge starts the chain at holding 17's record; halt interrupts it.
  void plan_records_start(TickContext& t, bool start_edge, bool start_bit) {
    if (t.halted) {
      records_.abort();
      end_press();
    } else if (start_edge && records_.status() != RecordStatus::running) {
      records_ack_ = true;
      const PositionRecord* first = records_.start(params_.records, plc_.record_number);
      if (first != nullptr) start_record(*first);
    }
    if (!start_bit) records_ack_ = false;
    t.move_done = !t.halted && demand_.arrived();
  }

  // A record's move, as a Profile Position set-point (relative to the preceding target);
  // a force record's move is the approach of a press with the record's force.
  void start_record(const PositionRecord& r) {
    end_press();  // a force record before this one hands over here
    if (r.relative == 0 && homing_blocks()) {
      records_.abort();
      raise(ErrorCode::homing_required);
      return;
    }
    const MoveRequest request{r.target_nm, static_cast<std::uint32_t>(r.velocity_um_s),
                              static_cast<std::uint32_t>(r.acceleration_um_s2),
                              static_cast<std::uint32_t>(r.deceleration_um_s2)};
    if (r.mode == static_cast<std::int32_t>(RecordMode::force)) {
      if (!start_press(request, r.relative != 0, static_cast<Real>(r.force_n))) {
        records_.abort();
        return;
      }
      records_.began(m_to_nm(s_.y_est_m), pp_.active().target_nm);
      return;
    }
    const SetPoint point =
        ProfilePosition::make_set_point(request, r.relative != 0, pp_.active().target_nm, limits());
    pp_.command(point);
    window_timer_.reset();
    target_reached_ = false;
    records_.began(m_to_nm(s_.y_est_m), point.target_nm);
    start_move(point);
  }

  // Statusword bits 13/12/10 in homing, as CiA 402 defines them.
  std::uint16_t homing_bits() const {
    const std::uint16_t rest = at_rest_ ? sw::target_reached : 0;
    switch (homing_.status()) {
      case HomingStatus::not_started:
        return sw::target_reached;
      case HomingStatus::running:
        return 0;
      case HomingStatus::attained:
        return static_cast<std::uint16_t>(sw::set_point_acknowledge | rest);
      case HomingStatus::error:
        return static_cast<std::uint16_t>(sw::following_error | rest);
      case HomingStatus::interrupted:
        return demand_.stopped() ? sw::target_reached : 0;
    }
    return 0;
  }

  // Record select: 12 acknowledges the start while bit 4 is high, 10 the chain's end (or a
  // halt's stop), 13 a record that cannot run.
  std::uint16_t record_bits() const {
    std::uint16_t word = records_ack_ ? sw::set_point_acknowledge : 0;
    if (pp_.limit_active()) word |= sw::internal_limit_active;
    if (force_.pressing()) word |= sw::force_control_active;
    switch (records_.status()) {
      case RecordStatus::idle:
      case RecordStatus::done:
        return static_cast<std::uint16_t>(word | sw::target_reached);
      case RecordStatus::running:
        return word;
      case RecordStatus::error:
        return static_cast<std::uint16_t>(word | sw::following_error | sw::target_reached);
      case RecordStatus::interrupted:
        return static_cast<std::uint16_t>(word | (demand_.stopped() ? sw::target_reached : 0));
    }
    return word;
  }

  // ---- force mode (mode -3) ---------------------------------------------------------------
  // Bit 4's rising edge starts a press: the approach to holding 2 (absolute, or relative
  // with bit 6) on the profile objects. Halt interrupts it: braking during the approach,
  // the position law holding where the piston is during the press.
  void plan_force(TickContext& t, bool start_edge, bool start_bit) {
    if (t.halted && force_.active()) {
      end_press();
    } else if (start_edge && !t.halted && !force_.active()) {
      force_ack_ = true;
      start_press(move_request(), (plc_.controlword & cw::relative) != 0,
                  static_cast<Real>(params_.force.target_n));
    }
    if (!start_bit) force_ack_ = false;
    t.move_done = !t.halted && demand_.arrived();
  }

  // Without pressure readings there is no force to hold, and a force beyond the supply's
  // reach can never be reached: each refused with its own fault, the approach does not
  // start (false).
  bool start_press(const MoveRequest& request, bool relative, Real target_n) {
    if (!s_.has_pressures) {
      force_.refuse();
      raise(ErrorCode::force_without_pressure_sensors);
      return false;
    }
    if (std::fabs(target_n) >
        control::reachable_force_n(params_.axis_model.model, target_n >= Real(0))) {
      force_.refuse();
      raise(ErrorCode::force_out_of_reach);
      return false;
    }
    if (!relative && homing_blocks()) {
      raise(ErrorCode::homing_required);
      return false;
    }
    const SetPoint point =
        ProfilePosition::make_set_point(request, relative, pp_.active().target_nm, limits());
    pp_.command(point);
    window_timer_.reset();
    target_reached_ = false;
    force_.start(target_n);
    start_move(point);
    return true;
  }

  // A press under way ends: the position law holds where the piston is (an approach
  // brakes on halt's ramp, or goes on as the next record's move).
  void end_press() {
    const bool pressing = force_.pressing();
    force_.abort();
    if (pressing) hold_here();
  }

  // One tick of the press: the force loop's command, fed forward with the axis model at
  // this position and these pressures (the valve's force rate per command K_q, the air's
  // stiffness K). Beyond the permitted stroke
  // nothing resists the force: the position law takes over here and stops the piston
  // (the closed centre alone would let the trapped air push it on), then plan() faults.
  // Pressure readings lost fault at once.
  Real press_step(const TickContext& t) {
    const Real safe = params_.unit.safe_valve_command;
    if (!t.reading.has_pressures) {
      force_.abort();
      raise(ErrorCode::force_without_pressure_sensors);
      sm_.enter_fault_reaction();
      return safe;
    }
    const Real u = force_.press(params_.force, params_.axis_model.model, t.dt_s, t.elapsed_us,
                                s_.y_est_m, s_.v_est_m_s, t.reading.pa_pa, t.reading.pb_pa,
                                s_.force_n, params_.unit.valve_limit);
    s_.u_law = u;
    if (force_.status() == ForceStatus::stroke_exceeded) {
      hold_here();
      rest_timer_.reset();
      stroke_stopping_ = true;
      stroke_stop_us_ = 0;
      return safe;  // this one tick; the law holds from the next one
    }
    if (!finite(u)) {
      force_.abort();
      raise(ErrorCode::internal_software);
      sm_.enter_fault_reaction();
      return safe;
    }
    return u;
  }

  // Statusword in mode -3: 12 acknowledges the start while bit 4 is high, 14 the force
  // loop drives, 10 force reached (in the window for its time after the ramp; not started,
  // or interrupted and stopped, as in the other modes), 11 the approach clamped.
  std::uint16_t force_bits() const {
    std::uint16_t word = force_ack_ ? sw::set_point_acknowledge : 0;
    if (pp_.limit_active()) word |= sw::internal_limit_active;
    switch (force_.status()) {
      case ForceStatus::idle:
      case ForceStatus::refused:
      case ForceStatus::stroke_exceeded:
        return static_cast<std::uint16_t>(word | sw::target_reached);
      case ForceStatus::approaching:
        return word;
      case ForceStatus::ramping:
        return static_cast<std::uint16_t>(word | sw::force_control_active);
      case ForceStatus::holding:
        return static_cast<std::uint16_t>(word | sw::force_control_active |
                                          (force_.reached() ? sw::target_reached : 0));
      case ForceStatus::interrupted:
        return static_cast<std::uint16_t>(word | (demand_.stopped() ? sw::target_reached : 0));
    }
    return word;
  }

  // ---- commissioning (mode -1) ------------------------------------------------------------
  // The law drives in Profile Position (and brakes a fault reaction); in commissioning the
  // routine drives while Operation enabled and nothing does otherwise (safe command).
  bool law_drives(DriveState state) const {
    return (controller_active(state) && plc_.mode_of_operation != kModeCommissioning) ||
           braking_fault_reaction();
  }
  bool commissioning_drives(DriveState state) const {
    return state == DriveState::operation_enabled && plc_.mode_of_operation == kModeCommissioning;
  }

  // An installation fault stands: the drive may enter (or stay in) Operation enabled only
  // in commissioning, to run the movement test again.
  bool refuse_enable(DriveState before) const {
    if (installation_fault_ == ErrorCode::none) return false;
    if (plc_.mode_of_operation == kModeCommissioning) return false;
    const bool enabling =
        decode_command(plc_.controlword) == Command::enable_operation &&
        (before == DriveState::switched_on || before == DriveState::quick_stop_active);
    return enabling || before == DriveState::operation_enabled;
  }

  commissioning::CommissioningConfig<Real> commissioning_config() const {
    commissioning::CommissioningConfig<Real> cfg;
    cfg.nominal = params_.axis_model.model;
    cfg.soft_min_m = nm_to_m(params_.unit.soft_limit_min_nm);
    cfg.soft_max_m = nm_to_m(params_.unit.soft_limit_max_nm);
    cfg.period_s = static_cast<Real>(params_.unit.cycle_us) * Real(1e-6);
    return cfg;
  }

  // One tick of the routine on this tick's reading: its command (within valve_limit), and
  // what its end means: an installation fault latched and raised, a passed movement test
  // clearing the latch, the identified model written into the axis model.
  Real commission_step(const TickContext& t) {
    using commissioning::CommissioningStatus;
    using Phase = typename commissioning::Commissioning<Real>::Phase;
    Real u = params_.unit.safe_valve_command;
    if (routine_.status() == CommissioningStatus::running) {
      commissioning::CommissioningInput<Real> in;
      in.time_us = s_.time_us;
      in.position_m = s_.x_meas_m;
      in.has_pressures = t.reading.has_pressures;
      in.pa_pa = t.reading.pa_pa;
      in.pb_pa = t.reading.pb_pa;
      const Real cmd = routine_.step(in);
      const Real lim = params_.unit.valve_limit;
      if (routine_.status() == CommissioningStatus::running)
        u = cmd > lim ? lim : (cmd < -lim ? -lim : cmd);
      if (routine_.phase() > Phase::movement_settle &&
          routine_.status() != CommissioningStatus::error)
        installation_fault_ = ErrorCode::none;  // the movement test passed
      if (routine_.status() == CommissioningStatus::done) adopt_identified_model();
      const ErrorCode installation = installation_fault_code(routine_.result().error);
      if (routine_.status() == CommissioningStatus::error && installation != ErrorCode::none) {
        installation_fault_ = installation;
        raise(installation);
        sm_.enter_fault_reaction();
        u = params_.unit.safe_valve_command;
      }
    }
    return u;
  }

  // The routine's model replaces the axis model (and the product law's copy) when the set
  // stays valid; else the run counts as failed.
  void adopt_identified_model() {
    UnitParameters<Real> next = params_;
    next.axis_model.model = routine_.result().model;
    next.axis_model.identified = 1;
    if (!parameters_valid(next)) {
      model_refused_ = true;
      return;
    }
    params_.axis_model = next.axis_model;
    params_.law.product_smc.model = next.axis_model.model;
    if constexpr (requires(Law & law) { law.params() = params_.law; }) {
      law_.params().product_smc.model = next.axis_model.model;
    }
  }

  // The report the input registers read: live while running, kept once ended.
  void publish_commissioning() {
    using commissioning::CommissioningStatus;
    const CommissioningStatus status = routine_.status();
    report_.status = status;
    report_.error = routine_.result().error;
    if (status == CommissioningStatus::running) {
      report_.phase = static_cast<std::uint16_t>(routine_.phase());
      report_.progress_percent = static_cast<std::uint16_t>(routine_.progress_percent());
      model_refused_ = false;
    }
    if (status == CommissioningStatus::done && model_refused_) {
      report_.status = CommissioningStatus::error;
      report_.error = commissioning::CommissioningError::identification_failed;
    }
    if (report_.status == CommissioningStatus::done) {
      report_.phase = static_cast<std::uint16_t>(routine_.phase());
      report_.progress_percent = 100;
    }
    if (status != CommissioningStatus::idle) report_.figures = routine_.result().figures;
  }

  // Statusword bits 13 (error), 12 (attained) and 10 (target reached) in commissioning,
  // as CiA 402 defines them for homing.
  std::uint16_t commissioning_bits() const {
    using commissioning::CommissioningStatus;
    switch (report_.status) {
      case CommissioningStatus::idle:
        return sw::target_reached;
      case CommissioningStatus::running:
        return 0;
      case CommissioningStatus::done:
        return sw::set_point_acknowledge | sw::target_reached;
      case CommissioningStatus::error:
        return static_cast<std::uint16_t>(sw::following_error |
                                          (at_rest_ ? sw::target_reached : 0));
    }
    return 0;
  }

  MoveRequest move_request() const {
    return {plc_.target_position_nm, plc_.profile_velocity_um_s, plc_.profile_acceleration_um_s2,
            plc_.profile_deceleration_um_s2};
  }
  PositionLimits limits() const {
    return {params_.unit.soft_limit_min_nm, params_.unit.soft_limit_max_nm};
  }
  // A profile value of 0, or one above the unit's maximum, means the unit's maximum.
  static Real profile_or_max(std::uint32_t requested, std::uint32_t maximum) {
    return um_to_m(requested == 0 || requested > maximum ? maximum : requested);
  }
  Real max_deceleration() const {
    return profile_or_max(pp_.active().deceleration_um_s2, params_.unit.max_acceleration_um_s2);
  }
  Real quick_stop_deceleration() const {
    return um_to_m(params_.unit.quick_stop_deceleration_um_s2);
  }

  void start_move(const SetPoint& sp) {
    MoveProfile<Real> profile;
    profile.v_max_m_s = profile_or_max(sp.velocity_um_s, params_.unit.max_velocity_um_s);
    profile.a_max_m_s2 = profile_or_max(sp.acceleration_um_s2, params_.unit.max_acceleration_um_s2);
    profile.d_max_m_s2 = profile_or_max(sp.deceleration_um_s2, params_.unit.max_acceleration_um_s2);
    demand_.move_to(nm_to_m(sp.target_nm), profile);
  }

  ControlInput<Real> control_input(Real dt_s, const AxisReading<Real>& r) const {
    ControlInput<Real> ci;
    ci.dt_s = dt_s;
    ci.y_d_m = s_.y_d_m;
    ci.y_d_dot_m_s = s_.y_d_dot_m_s;
    ci.y_d_ddot_m_s2 = s_.y_d_ddot_m_s2;
    ci.y_m = s_.y_est_m;
    ci.v_m_s = s_.v_est_m_s;
    ci.a_m_s2 = s_.a_est_m_s2;
    ci.e_m = s_.e_m;
    ci.e_dot_m_s = s_.e_dot_m_s;
    ci.e_ddot_m_s2 = s_.e_ddot_m_s2;
    ci.has_pressures = r.has_pressures;
    ci.pa_pa = r.pa_pa;
    ci.pb_pa = r.pb_pa;
    return ci;
  }

  std::uint16_t statusword(bool warning) const {
    std::uint16_t word = state_bits(sm_.state()) | sw::remote;
    if (warning) word |= sw::warning;
    if (plc_.mode_of_operation == kModeCommissioning) {
      if (sm_.state() == DriveState::operation_enabled) word |= commissioning_bits();
      return word;
    }
    if (sm_.state() == DriveState::operation_enabled && plc_.mode_of_operation == kModeHoming) {
      word |= homing_bits();
    } else if (sm_.state() == DriveState::operation_enabled &&
               plc_.mode_of_operation == kModeRecords) {
      word |= record_bits();
    } else if (sm_.state() == DriveState::operation_enabled &&
               plc_.mode_of_operation == kModeForce) {
      word |= force_bits();
    } else if (sm_.state() == DriveState::operation_enabled) {
      if (target_reached_) word |= sw::target_reached;
      if (pp_.limit_active()) word |= sw::internal_limit_active;
      if (pp_.acknowledged()) word |= sw::set_point_acknowledge;
    }
    if (following_error_latched_) word |= sw::following_error;
    return word;
  }

  UnitParameters<Real> params_{};
  PlcObjects plc_{};
  UnitSnapshot<Real> s_{};
  Cia402StateMachine sm_{};
  ProfilePosition pp_{};
  AxisIo<Real> io_{};
  estimation::Estimator<Real> estimator_{};
  DemandChannel<Real> demand_{};
  Law law_{};
  TickTimer timer_{};
  PositionSensorMonitor sensor_monitor_{};
  PositionPlausibilityMonitor<Real> plausibility_monitor_{};
  FollowingErrorMonitor<Real> following_monitor_{};
  SupplyPressureMonitor<Real> pressure_monitor_{};
  CommunicationWatchdog watchdog_{};
  DwellTimer window_timer_{};
  FaultHistory faults_{};
  commissioning::Commissioning<Real> routine_{};
  commissioning::CommissioningReport<Real> report_{};
  DwellTimer rest_timer_{};
  // Below this speed (for position_window_time) the piston counts as at rest (bit 10 of
  // an ended routine): about two counts of the 10 um encoder per tick.
  static constexpr Real kRestSpeed_m_s = Real(0.01);
  std::uint64_t uptime_us_ = 0;  // since power-up (the first tick's micros())
  std::uint32_t last_time_us_ = 0;
  std::uint32_t tick_period_us_ = UnitConfig<Real>{}.cycle_us;
  ErrorCode error_code_ = ErrorCode::none;
  FaultReaction reaction_ = FaultReaction::immediate_safe_state;
  ParameterCommand pending_command_ = ParameterCommand::none;
  std::uint16_t command_status_ = param_status::idle_ok;
  bool new_fault_ = false;
  bool parameter_error_ = false;
  bool estimator_primed_ = false;
  bool braking_started_ = false;
  bool was_halted_ = false;
  bool target_reached_ = false;
  bool following_error_latched_ = false;
  ErrorCode installation_fault_ = ErrorCode::none;
  std::int16_t mode_before_ = kModeProfilePosition;
  bool start_bit_before_ = false;
  bool at_rest_ = false;
  bool model_refused_ = false;
  Homing<Real> homing_{};
  RecordSequencer records_{};
  std::int64_t home_shift_nm_ = 0;  // position = sensor position + shift (homing)
  bool records_ack_ = false;
  ForceMode<Real> force_{};
  bool force_ack_ = false;
  bool stroke_stopping_ = false;  // stroke exceeded: stopping before the fault
  std::uint32_t stroke_stop_us_ = 0;
  static constexpr std::uint32_t kStrokeStopMaxUs = 1'000'000;
};

}  // namespace servopneu::fw::unit
