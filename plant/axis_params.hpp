#pragma once
// Parameters of the physics twin, SI units in every name. Defaults and presets are listed
// with their sources in docs/twin.md; each carries its source (est. = engineering
// estimate within published ranges, kept as a default and overridable).
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace servopneu::plant {

// Physical constants (docs/twin.md, "Defaults and sources").
inline constexpr double kGasConstantJPerKgK = 287.0;
inline constexpr double kAirTemperatureK = 293.15;
inline constexpr double kAtmosphericPressurePa = 1.013e5;
inline constexpr double kGravityMPerS2 = 9.81;
inline constexpr double kIso6358ReferenceDensityKgPerM3 = 1.185;  // at T0 = 293.15 K
inline constexpr double kIso6358ReferenceTemperatureK = 293.15;

enum class CylinderKind { single_rod, rodless };

struct CylinderParams {
  CylinderKind kind = CylinderKind::single_rod;
  double bore_m = 0.025;
  double rod_m = 0.010;  // ignored for rodless
  double stroke_m = 0.200;
  double dead_volume_a_m3 = 10e-6;  // cap side, includes tubing
  double dead_volume_b_m3 = 10e-6;  // rod side, includes tubing
  double moving_mass_kg = 0.2;      // piston + rod (+ carriage), without payload
  // End stops: stiff, damped contact (elastomer cushion class, est.).
  double end_stop_stiffness_n_per_m = 1e7;
  double end_stop_damping_n_s_per_m = 2e3;
  // The damping builds up over the first part of the compression, so that the contact force
  // starts from zero instead of jumping to -c*v at first touch (Hunt & Crossley 1975, ASME J.
  // Appl. Mech. 42(2), make it proportional to the penetration); 0.1 mm, est.
  double end_stop_damping_depth_m = 0.1e-3;
};

struct LoadParams {
  double payload_kg = 0.0;
  double inclination_deg = 0.0;  // 0 horizontal, 90 vertical with the rod up
  double spring_n_per_m = 0.0;
  double spring_preload_n = 0.0;  // spring force at x = spring_rest_position_m
  double spring_rest_position_m = 0.0;
  double viscous_load_n_s_per_m = 0.0;  // the thesis's d (external damping), beyond seals
  // External force profile F_ext(t), piecewise linear between [t_s, force_n] points.
  std::vector<std::pair<double, double>> external_force_n;
};

enum class ThermoModel { polytropic, isothermal };

struct GasParams {
  ThermoModel model = ThermoModel::polytropic;
  // Richer & Hurmuzlu 2000 (ASME JDSMC 122(3)); isothermal forces all three to 1.
  double alpha_in = 1.4;
  double alpha_out = 1.0;
  double alpha = 1.2;
  double supply_pressure_pa = 6e5 + kAtmosphericPressurePa;  // 6 bar gauge default
  double atmospheric_pressure_pa = kAtmosphericPressurePa;
  double temperature_k = kAirTemperatureK;
  // Mean of the two chamber pressures that reset_at_rest() sets (the load is carried by
  // their difference); 0 = mid-pressure (p_supply + p_atm)/2, about 4 bar abs at 6 bar gauge,
  // the operating point of the stiffness sanity figure (docs/twin.md).
  double rest_mean_pressure_pa = 0.0;
  // From this time on the supply line is cut (a burst hose, a closed main valve): the
  // valve's supply port sees the atmosphere. Infinity = never.
  double supply_lost_at_s = std::numeric_limits<double>::infinity();
};

enum class FlowModel { iso6358, nozzle };

enum class ActuatorKind { proportional, onoff };

struct ProportionalValveParams {
  std::string size = "MPYE-5-1/8-HF";
  double sonic_conductance_max_m3_per_s_pa = 2.83e-8;  // C_max at full spool, b = 0.25
  double critical_ratio = 0.25;                        // ISO 6358 b
  double laminar_ratio = 0.999;                        // linearize above this r
  double natural_frequency_hz = 100.0;                 // spool, est. (MPYE 65-125 Hz)
  double damping_ratio = 0.7;                          // spool, est.
  double overlap = 0.015;                              // fraction of travel, est. 1-2 %
  double leakage_conductance_m3_per_s_pa = 1e-11;      // at centre, est.
  // Nozzle (St Venant-Wantzel) alternative, the thesis's eqs. 3.11-3.12.
  double nozzle_discharge_coefficient = 0.8;  // mu, est.
  double nozzle_critical_ratio = 0.528;
};

struct OnOffValveParams {
  double sonic_conductance_m3_per_s_pa = 7e-9;  // per 2/2 valve, est.
  double critical_ratio = 0.3;
  double switching_delay_s = 0.003;  // est. 2-5 ms
  double rise_time_s = 0.002;        // est.; 10-90 % (first order) or full (ramp)
  bool ramp_rise = false;            // false: first-order rise, true: linear ramp
};

struct ValveParams {
  ActuatorKind kind = ActuatorKind::proportional;
  FlowModel flow_model = FlowModel::iso6358;
  ProportionalValveParams proportional;
  OnOffValveParams onoff;
};

enum class FrictionModel { lugre, karnopp, none };

struct FrictionParams {
  FrictionModel model = FrictionModel::lugre;
  // Standard-seal cylinders 25-32 mm bore, est. within published ranges.
  double static_n = 25.0;
  double coulomb_n = 18.0;
  double viscous_n_s_per_m = 60.0;
  double stribeck_m_per_s = 0.01;
  double bristle_stiffness_n_per_m = 1e6;  // LuGre sigma_0
  double bristle_damping_n_s_per_m = 0.0;  // LuGre sigma_1; 0 = 2*sqrt(sigma_0*M)
  double karnopp_stick_band_m_per_s = 1e-4;
  // Inside the Karnopp stick band the friction also cancels the residual velocity with this
  // time constant, so a stuck piston does not creep at up to the band speed (est.).
  double karnopp_stick_time_constant_s = 1e-3;
};

enum class IntegratorMode { fast, reference };

struct IntegratorParams {
  IntegratorMode mode = IntegratorMode::fast;
  // Fixed step of the fast mode (the model lowers it to the stability limit of the axis if
  // needed). 250 us: 8 steps per 2 ms tick, below 1 um from the reference on the standard
  // open-loop scenario and on repeated stop impacts (tests/plant/
  // integrator_convergence_test.cpp, docs/twin.md).
  double fast_step_s = 250e-6;
  // Fast mode: a segment (a tick between valve switches) is first tried in long steps, the
  // fewest within the explicit stages' stability limit away from the stops (about 1 ms for
  // the bare dsnu25), each checked by the embedded third-order error estimate against
  // long_step_tolerance (relative, on the reference's component scales); a segment that
  // fails is integrated in fixed steps as before. false (the default): fixed steps only.
  // Off here: in closed loop the long steps changed the thesis's fig 9/10 run (it no
  // longer settled within one count, where the reference integrator and the fixed steps
  // settle). A scenario sets it through integrator.long_steps, whose default "auto" turns
  // it on in open-loop runs only (sim::takes_long_steps); the benchmarks compare both.
  bool long_steps = false;
  double long_step_tolerance = 1e-5;
  double reference_tolerance = 1e-9;   // relative tolerance of the adaptive reference mode
  double reference_max_step_s = 1e-3;  // upper bound of the adaptive step
};

enum class PositionSensorKind { incremental, absolute_ssi, fine_incremental };

// A position-sensor fault the twin injects during [at_s, at_s + duration_s).
enum class SensorFaultKind {
  none,
  stuck_line,   // the cable is cut, pull-ups hold the lines high: SSI frames all ones, A/B = 11
  frozen,       // the reading stays where it was (a loose encoder head)
  noise_burst,  // Gaussian noise of noise_m RMS on the reading, one draw per period (EMI)
};

struct SensorFaultParams {
  SensorFaultKind kind = SensorFaultKind::none;
  double at_s = 0.0;
  double duration_s = std::numeric_limits<double>::infinity();
  double noise_m = 1e-3;
  bool active_at(double t_s) const {
    return kind != SensorFaultKind::none && t_s >= at_s && t_s - at_s < duration_s;
  }
};

struct SensorParams {
  PositionSensorKind kind = PositionSensorKind::incremental;
  double incremental_resolution_m = 10e-6;   // LINIMIK MSA 320: 0.01 mm per count
  double absolute_resolution_m = 1e-6;       // Balluff BTL-S101 class: 0.001 mm
  double absolute_latency_s = 0.5e-3;        // SSI read latency, est. 0.5 ms
  int ssi_bits = 24;                         // Gray-coded position bits per frame
  double fine_resolution_m = 4e-6 / 1024.0;  // 4 um period, 1024-fold interpolation
  double position_noise_m = 0.0;             // RMS, before quantization; 0 = none
  bool has_pressure_sensors = false;         // 0-10 bar abs, 12 bit
  double pressure_noise_pa = 0.0;            // RMS
  unsigned seed = 1;                         // noise generator seed
  SensorFaultParams fault;                   // injected by the twin's HAL (sim/twin_hal.hpp)
};

// Installation faults: the axis as mis-assembled, each honest physics of the wrong
// assembly (what the unit's movement test must find), never a change of the parts.
struct WiringFaultParams {
  bool tubing_swapped = false;      // valve ports 2 and 4 go to chambers B and A
  bool valve_disconnected = false;  // no command reaches the valve: its spool stays centred
  bool sensor_reversed = false;     // the position sensor counts the wrong way
};

struct AxisParams {
  std::string preset = "dsnu25";
  CylinderParams cylinder;
  LoadParams load;
  GasParams gas;
  ValveParams valve;
  FrictionParams friction;
  IntegratorParams integrator;
  SensorParams sensor;
  WiringFaultParams wiring;

  double moving_mass_total_kg() const { return cylinder.moving_mass_kg + load.payload_kg; }
};

// The reference axes of docs/twin.md: "dsnu25", "dnc32", "dgpl25".
// Returns false for an unknown name.
bool axis_preset(const std::string& name, AxisParams& out);
std::vector<std::string> axis_preset_names();

}  // namespace servopneu::plant
