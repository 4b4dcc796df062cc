#pragma once
// The physics twin of one servopneumatic axis: cylinder + chambers + valve + friction,
// integrated over a period with the actuator command held (zero-order hold).
// Host code: may allocate at construction, never in advance() (a copy restores its sample
// buffer once, on its first advance()). The constructor throws std::invalid_argument for an
// unusable parameter set (plant/axis_params_check.hpp).
#include <cstdint>
#include <span>
#include <vector>

#include "plant/axis_dynamics.hpp"
#include "plant/axis_params.hpp"
#include "plant/dormand_prince.hpp"
#include "plant/position_sample.hpp"

namespace servopneu::plant {

struct ActuatorCommand {
  double valve_volts = 5.0;     // proportional valve, 0..10 V, 5 V = closed centre
  std::uint8_t onoff_mask = 0;  // on/off valves: bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R
};

struct AxisState {
  double time_s = 0;
  double x_m = 0;  // piston position, 0 at the cap end
  double v_m_s = 0;
  double pa_pa = 0;  // chamber A (cap side), absolute
  double pb_pa = 0;  // chamber B (rod side), absolute
  double spool = 0;  // normalized spool position, -1..1
  double spool_rate_per_s = 0;
  double bristle_z_m = 0;  // LuGre internal state
  double mass_a_kg = 0;    // air mass in each chamber (for conservation checks)
  double mass_b_kg = 0;
  double air_from_supply_kg = 0;           // cumulative, for consumption
  double onoff_opening[4] = {0, 0, 0, 0};  // 0..1 effective opening of each on/off valve
};

// Quantities derived from the state (not integrated), for logging and tests.
struct AxisOutputs {
  double acceleration_m_s2 = 0;
  double friction_force_n = 0;
  double end_stop_force_n = 0;
  double mdot_a_kg_s = 0;  // net mass flow into chamber A
  double mdot_b_kg_s = 0;
  double mdot_supply_kg_s = 0;
};

class AxisModel {
 public:
  explicit AxisModel(const AxisParams& params);

  // Piston at rest at x_m, valve centred, chamber pressures in static balance with the
  // load (gravity, spring) at that position. A load beyond the supply's force leaves the
  // chambers at their limits and the remainder on the seal (LuGre: the bristles deflected
  // to carry it) if the static friction holds it; beyond that there is no rest and the
  // piston moves.
  void reset_at_rest(double x_m);
  // Set an arbitrary state (tests); masses are derived from pressures and volumes.
  void set_state(const AxisState& state);

  // Integrate dt_s with the command held. Never produces NaN, negative pressure or a
  // piston beyond the end stops, for any input.
  void advance(double dt_s, const ActuatorCommand& command);

  const AxisState& state() const { return state_; }
  AxisOutputs outputs() const;
  const AxisParams& params() const { return params_; }

  // Geometry helpers.
  double area_a_m2() const;
  double area_b_m2() const;
  double volume_a_m3(double x_m) const;
  double volume_b_m3(double x_m) const;

  // Added for the sensors and the tests (not part of the original contract):
  // The piston trajectory inside the last advance(), one sample per accepted integration
  // substep, in time order, ending at state().x_m. At most kMaxSubstepSamples; beyond that
  // the last sample is overwritten (it still ends at the final position).
  std::span<const PositionSample> substep_positions() const { return substeps_; }
  static constexpr std::size_t kMaxSubstepSamples = 8192;
  // Integration substeps taken so far (fast: fixed steps, a long step counting its three
  // stepper calls; reference: accepted + rejected).
  long integration_steps() const;
  // Fast mode: segments integrated as one checked long step, and tries refused.
  long long_steps_taken() const { return long_steps_taken_; }
  long long_steps_refused() const { return long_steps_refused_; }
  // The step the fast mode uses: IntegratorParams::fast_step_s, reduced if needed to the
  // explicit stages' stability limit of this axis (end-stop contact, stuck bristle).
  double fast_step_s() const { return fast_step_s_; }
  // The force the chambers put on the piston, p_a*A_a - p_b*A_b - p_atm*(A_a - A_b).
  double pneumatic_force_n() const;
  // The ODE itself, for tests that need its parts (friction, flows, geometry).
  const AxisDynamics& dynamics() const { return dynamics_; }

 private:
  void load_state_vector();
  void store_state_vector();
  void substep_sample(double t_s, double x_m);
  void advance_segment(double t1_s);
  void fast_step(double t_s, double h_s);
  bool try_long_step(double t0_s, double t1_s);

  AxisParams params_;
  AxisState state_;
  ActuatorCommand command_;
  AxisDynamics dynamics_;
  StateVector s_{};
  DormandPrinceStepper<kStateSize> reference_;
  double fast_step_s_;    // the fast mode's step: fast_step_s within the stability limit
  double long_step_s_;    // the longest long step: the stability limit away from the stops
  double contact_omega_;  // sqrt(k_stop / M), rad/s
  long fast_steps_ = 0;
  // Long steps (IntegratorParams::long_steps): segments still to skip after a refused try,
  // and the current back-off (doubling up to kMaxLongStepBackoff while they keep failing).
  int long_step_skip_ = 0;
  int long_step_backoff_ = 0;
  long long_steps_taken_ = 0;
  long long_steps_refused_ = 0;
  static constexpr int kMaxLongStepBackoff = 16;
  StateVector f_start_{};  // fast mode: derivative and stiff rates at s_
  StateVector rates_start_{};
  std::vector<PositionSample> substeps_;
};

}  // namespace servopneu::plant
