#include "plant/axis_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "plant/axis_params_check.hpp"
#include "plant/etd_rk4.hpp"

namespace servopneu::plant {

namespace {

// A step result that is finite and physically possible (a diverged explicit step is not).
bool plausible(const StateVector& s, double supply_pa, double stroke_m) {
  // A NaN or an infinity anywhere makes the sum non-finite.
  double sum = 0.0;
  for (const double value : s) sum += value;
  if (!std::isfinite(sum)) return false;
  return std::abs(s[kV]) < 1e3 && std::abs(s[kX]) < 10.0 * stroke_m + 1.0 &&
         s[kPa] < 1e3 * supply_pa && s[kPb] < 1e3 * supply_pa;
}

DormandPrinceStepper<kStateSize> reference_stepper(const AxisParams& p) {
  DormandPrinceStepper<kStateSize> d;
  d.rtol = p.integrator.reference_tolerance;
  d.max_step_s = p.integrator.reference_max_step_s;
  // Typical magnitudes: they turn the relative tolerance into an absolute one near zero.
  d.scale[kX] = p.cylinder.stroke_m;
  d.scale[kV] = 1.0;
  d.scale[kPa] = 1e5;
  d.scale[kPb] = 1e5;
  d.scale[kSpool] = 1.0;
  d.scale[kSpoolRate] = 100.0;
  d.scale[kBristle] = std::max(p.friction.static_n, 1.0) / p.friction.bristle_stiffness_n_per_m;
  d.scale[kMassA] = 1e-4;
  d.scale[kMassB] = 1e-4;
  d.scale[kSupplyMass] = 1e-4;
  return d;
}

// The fast mode's explicit stages see the mechanical modes the exponential part does not
// take: end-stop contact and the stuck bristle, a mass on stiffness K = k_stop + sigma_0 and
// damping C = c_stop + sigma_1 + sigma_2 + d. Their largest eigenvalue |lambda| bounds the
// step: 2.5/|lambda| stays inside the classical fourth-order stability region (2.78 on the
// real axis, about 2.6 along the 135 degree ray).
// Without the stops (in_contact false): the limit of a long step, which never touches one.
double fast_step_limit_s(const AxisDynamics& d, const AxisParams& p, bool with_stops = true) {
  const double m = d.moving_mass_kg();
  const bool lugre = p.friction.model == FrictionModel::lugre;
  const double stops = with_stops ? 1.0 : 0.0;
  const double k = stops * p.cylinder.end_stop_stiffness_n_per_m +
                   (lugre ? p.friction.bristle_stiffness_n_per_m : 0.0);
  const double c = stops * p.cylinder.end_stop_damping_n_s_per_m +
                   (lugre ? d.friction().bristle_damping_n_s_per_m() : 0.0) +
                   p.friction.viscous_n_s_per_m + p.load.viscous_load_n_s_per_m;
  const double disc = c * c - 4.0 * k * m;
  const double lambda = disc < 0.0 ? std::sqrt(k / m) : (c + std::sqrt(disc)) / (2.0 * m);
  const double karnopp = p.friction.model == FrictionModel::karnopp
                             ? 1.0 / std::max(p.friction.karnopp_stick_time_constant_s, 1e-6)
                             : 0.0;
  return 2.5 / std::max({lambda, karnopp, 1e-9});
}

const AxisParams& validated(const AxisParams& params) {
  const std::string error = axis_params_error(params);
  if (!error.empty()) throw std::invalid_argument("axis parameters: " + error);
  return params;
}

}  // namespace

AxisModel::AxisModel(const AxisParams& params)
    : params_(validated(params)),
      dynamics_(params),
      reference_(reference_stepper(params)),
      fast_step_s_(std::min(std::max(params.integrator.fast_step_s, 1e-7),
                            fast_step_limit_s(dynamics_, params))),
      long_step_s_(std::max(fast_step_limit_s(dynamics_, params, false), fast_step_s_)),
      contact_omega_(
          std::sqrt(params.cylinder.end_stop_stiffness_n_per_m / dynamics_.moving_mass_kg())) {
  substeps_.reserve(kMaxSubstepSamples);
  reset_at_rest(0.5 * params.cylinder.stroke_m);
}

double AxisModel::area_a_m2() const {
  return dynamics_.cylinder().area_a_m2();
}
double AxisModel::area_b_m2() const {
  return dynamics_.cylinder().area_b_m2();
}
double AxisModel::volume_a_m3(double x_m) const {
  return dynamics_.cylinder().volume_a_m3(x_m);
}
double AxisModel::volume_b_m3(double x_m) const {
  return dynamics_.cylinder().volume_b_m3(x_m);
}

long AxisModel::integration_steps() const {
  return fast_steps_ + reference_.accepted + reference_.rejected;
}

double AxisModel::pneumatic_force_n() const {
  return dynamics_.pneumatic_force_n(state_.pa_pa, state_.pb_pa);
}

void AxisModel::reset_at_rest(double x_m) {
  const double stroke = params_.cylinder.stroke_m;
  const double x = std::clamp(x_m, 0.0, stroke);
  const double aa = area_a_m2();
  const double ab = area_b_m2();
  const double atm = params_.gas.atmospheric_pressure_pa;
  const double supply = params_.gas.supply_pressure_pa;
  const double mean = params_.gas.rest_mean_pressure_pa > 0.0 ? params_.gas.rest_mean_pressure_pa
                                                              : 0.5 * (supply + atm);
  // The chambers carry the load at rest with friction unloaded (z = 0) wherever they can:
  // p_a*A_a - p_b*A_b - p_atm*(A_a - A_b) = -(gravity + spring + F_ext), (p_a + p_b)/2 = mean.
  const double needed_n = -dynamics_.load().total_n(state_.time_s, x, 0.0);
  double pb = (2.0 * mean * aa - needed_n - atm * (aa - ab)) / (aa + ab);
  double pa = 2.0 * mean - pb;
  // A load the mean level cannot hold: keep the weaker chamber at its limit and move the other
  // (a load beyond the supply's force is not balanced by the chambers: see the seal below).
  if (pb < atm) {
    pb = atm;
    pa = (needed_n + pb * ab + atm * (aa - ab)) / aa;
  } else if (pa < atm) {
    pa = atm;
    pb = (pa * aa - atm * (aa - ab) - needed_n) / ab;
  }
  const bool balanced = pa >= atm && pa <= supply && pb >= atm && pb <= supply;
  pa = std::clamp(pa, atm, supply);
  pb = std::clamp(pb, atm, supply);

  AxisState rest;
  rest.time_s = state_.time_s;
  rest.x_m = x;
  rest.pa_pa = pa;
  rest.pb_pa = pb;
  // A load the clamped chambers leave unbalanced, within the static friction, rests on the
  // seal: the LuGre bristles deflected so that sigma_0 z carries it (dz/dt = 0 at v = 0), as
  // they are on a piston that came to rest there. With z = 0 the remainder would hit the
  // unloaded bristles as a step at t = 0 and throw the piston off a rest it could keep.
  // (Only there: a balanced rest keeps z = 0 exactly.)
  const FrictionParams& f = params_.friction;
  const double unbalanced_n = dynamics_.pneumatic_force_n(pa, pb) - needed_n;
  if (!balanced && f.model == FrictionModel::lugre && f.bristle_stiffness_n_per_m > 0.0 &&
      x > 0.0 && x < stroke && std::fabs(unbalanced_n) <= f.static_n)
    rest.bristle_z_m = unbalanced_n / f.bristle_stiffness_n_per_m;
  set_state(rest);
  command_ = ActuatorCommand{};
}

void AxisModel::set_state(const AxisState& state) {
  state_ = state;
  state_.mass_a_kg = dynamics_.chamber().mass_kg(state.pa_pa, volume_a_m3(state.x_m));
  state_.mass_b_kg = dynamics_.chamber().mass_kg(state.pb_pa, volume_b_m3(state.x_m));
  std::uint8_t mask = 0;
  for (int i = 0; i < OnOffValves::kValves; ++i) {
    if (state.onoff_opening[i] >= 0.5) mask |= static_cast<std::uint8_t>(1U << i);
  }
  dynamics_.onoff_valves().reset(mask, state.time_s);
  for (int i = 0; i < OnOffValves::kValves; ++i) {
    state_.onoff_opening[i] = dynamics_.onoff_valves().opening(i, state.time_s);
  }
  command_.onoff_mask = mask;
  load_state_vector();
  dynamics_.project(s_);
  store_state_vector();
  substeps_.clear();
  substeps_.push_back(PositionSample{state_.time_s, state_.x_m});
}

void AxisModel::load_state_vector() {
  s_[kX] = state_.x_m;
  s_[kV] = state_.v_m_s;
  s_[kPa] = state_.pa_pa;
  s_[kPb] = state_.pb_pa;
  s_[kSpool] = state_.spool;
  s_[kSpoolRate] = state_.spool_rate_per_s;
  s_[kBristle] = state_.bristle_z_m;
  s_[kMassA] = state_.mass_a_kg;
  s_[kMassB] = state_.mass_b_kg;
  s_[kSupplyMass] = state_.air_from_supply_kg;
}

void AxisModel::store_state_vector() {
  state_.x_m = s_[kX];
  state_.v_m_s = s_[kV];
  state_.pa_pa = s_[kPa];
  state_.pb_pa = s_[kPb];
  state_.spool = s_[kSpool];
  state_.spool_rate_per_s = s_[kSpoolRate];
  state_.bristle_z_m = s_[kBristle];
  state_.mass_a_kg = s_[kMassA];
  state_.mass_b_kg = s_[kMassB];
  state_.air_from_supply_kg = s_[kSupplyMass];
}

void AxisModel::substep_sample(double t_s, double x_m) {
  const PositionSample sample{t_s, x_m};
  if (substeps_.size() < kMaxSubstepSamples) {
    substeps_.push_back(sample);
  } else {
    substeps_.back() = sample;
  }
}

void AxisModel::advance_segment(double t1_s) {
  const double t0_s = state_.time_s;
  const double span_s = t1_s - t0_s;
  if (span_s <= 0.0) return;
  if (params_.integrator.mode == IntegratorMode::reference) {
    dynamics_.hold_karnopp_phase(KarnoppPhase::by_velocity);
    // The reference records its trajectory at the ends of its own steps.
    const auto project_and_record = [this](double t_s, StateVector& s) {
      dynamics_.project(s);
      state_.time_s = t_s;
      substep_sample(t_s, s[kX]);
    };
    dormand_prince_integrate(dynamics_, t0_s, t1_s, s_, reference_, project_and_record);
    return;
  }
  const long steps = std::max(1L, static_cast<long>(std::ceil(span_s / fast_step_s_ - 1e-9)));
  const double h = span_s / static_cast<double>(steps);
  // The derivative and the stiff rates at the start; afterwards every step's end values serve
  // as the next step's start (the command and the valve timing are fixed inside a segment).
  if (params_.friction.model == FrictionModel::karnopp) {
    dynamics_.hold_karnopp_phase(dynamics_.friction().karnopp_phase(s_[kV]));
  }
  dynamics_.derivative_and_stiff_rates(t0_s, s_, f_start_, rates_start_);
  if (params_.integrator.long_steps && steps >= 3 && try_long_step(t0_s, t1_s)) return;
  for (long k = 0; k < steps; ++k) {
    const double t = t0_s + static_cast<double>(k) * h;
    fast_step(t, h);
    state_.time_s = (k + 1 == steps) ? t1_s : t0_s + static_cast<double>(k + 1) * h;
    substep_sample(state_.time_s, s_[kX]);
  }
}

bool AxisModel::try_long_step(double t0_s, double t1_s) {
  // While the piston rests or moves smoothly a segment needs no 250 us steps: it is tried in
  // the fewest equal steps within the stability limit of the explicit stages away from the
  // stops (long_step_s_), each checked by the embedded third-order estimate (etd_rk4.hpp)
  // against long_step_tolerance and by the same rules as a fixed step (rate change, no
  // end-stop contact, plausible, Karnopp phase unchanged). One step that fails refuses the
  // segment, which is then integrated in fixed steps from its start as before. A refused
  // try is not repeated on the next segments (back-off 1, 2, 4 .. 16 segments), so that
  // continuous motion pays for few failed tries.
  if (long_step_skip_ > 0) {
    --long_step_skip_;
    return false;
  }
  constexpr double kMaxRateChange = 1.0;
  constexpr long kMaxLongSteps = 16;
  const double span_s = t1_s - t0_s;
  const long n = static_cast<long>(std::ceil(span_s / long_step_s_ - 1e-9));
  const long fixed = static_cast<long>(std::ceil(span_s / fast_step_s_ - 1e-9));
  // Worth it only where it saves at least half of the fixed steps.
  if (2 * n > fixed || n > kMaxLongSteps) return false;
  const double h = span_s / static_cast<double>(n);
  const double stroke = params_.cylinder.stroke_m;
  const double supply = params_.gas.supply_pressure_pa;
  const double rtol = params_.integrator.long_step_tolerance;
  const auto& scale = reference_.scale;
  const Friction& friction = dynamics_.friction();
  const bool karnopp = friction.model() == FrictionModel::karnopp;
  const auto in_contact = [stroke](const StateVector& s) { return s[kX] < 0.0 || s[kX] > stroke; };
  const auto refuse = [this, karnopp] {
    ++long_steps_refused_;
    long_step_backoff_ = std::clamp(2 * long_step_backoff_, 1, kMaxLongStepBackoff);
    long_step_skip_ = long_step_backoff_;
    if (karnopp) dynamics_.hold_karnopp_phase(dynamics_.friction().karnopp_phase(s_[kV]));
    return false;
  };
  if (in_contact(s_)) return refuse();
  const KarnoppPhase phase = friction.karnopp_phase(s_[kV]);
  if (karnopp) dynamics_.hold_karnopp_phase(phase);

  StateVector s = s_;
  StateVector f = f_start_;
  StateVector rates = rates_start_;
  StateVector stage4, f_end, rates_end;
  std::array<double, kMaxLongSteps> x_m{};
  for (long j = 0; j < n; ++j) {
    const double tj = t0_s + static_cast<double>(j) * h;
    StateVector next = s;
    etd_rk4_step(dynamics_, tj, h, next, f, rates, &stage4);
    dynamics_.project(next);
    dynamics_.derivative_and_stiff_rates(j + 1 == n ? t1_s : tj + h, next, f_end, rates_end);
    fast_steps_ += 1;
    double change = 0.0;
    for (std::size_t i = 0; i < kStateSize; ++i) {
      change = std::max(change, std::abs(rates_end[i] - rates[i]) * h);
    }
    if (change > kMaxRateChange || in_contact(next) || !plausible(next, supply, stroke) ||
        (karnopp && friction.karnopp_phase(next[kV]) != phase)) {
      return refuse();
    }
    for (std::size_t i = 0; i < kStateSize; ++i) {
      // The bristle deflection is a displacement added to the piston's: its error is judged
      // on the stroke's scale like x, not on its own (F_s/sigma_0, some 30 um), which would
      // refuse every resting step for an error of picometres.
      const double typical = i == kBristle ? scale[kX] : scale[i];
      const double tol = rtol * (typical + std::max(std::abs(s[i]), std::abs(next[i])));
      if (!(etd_rk4_error_component(h, i, stage4, next, f_end, rates) <= tol)) return refuse();
    }
    s = next;
    f = f_end;
    rates = rates_end;
    x_m[static_cast<std::size_t>(j)] = s[kX];
  }
  s_ = s;
  f_start_ = f;
  rates_start_ = rates;
  ++long_steps_taken_;
  long_step_backoff_ = 0;
  for (long j = 0; j < n; ++j) {
    state_.time_s = j + 1 == n ? t1_s : t0_s + static_cast<double>(j + 1) * h;
    substep_sample(state_.time_s, x_m[static_cast<std::size_t>(j)]);
  }
  return true;
}

void AxisModel::fast_step(double t_s, double h_s) {
  // The exponential part is exact for rates that stay constant over the step. Where they
  // change a lot within it (a velocity reversal turns the LuGre bristle rate from 1e5/s to 0,
  // a chamber runs into its laminar branch) the explicit remainder carries the change, stable
  // only while |delta lambda|*h stays small: such a step is redone in substeps.
  constexpr double kMaxRateChange = 1.0;
  constexpr double kRestingSpeedMPerS = 1e-3;
  constexpr long kMaxSplit = 256;
  const double supply = params_.gas.supply_pressure_pa;
  const double stroke = params_.cylinder.stroke_m;
  const auto rate_change = [&](const StateVector& before, const StateVector& after) {
    double change = 0.0;
    for (std::size_t i = 0; i < kStateSize; ++i) {
      change = std::max(change, std::abs(after[i] - before[i]) * h_s);
    }
    return change;
  };

  const Friction& friction = dynamics_.friction();
  const bool karnopp = friction.model() == FrictionModel::karnopp;
  // Karnopp: every stage of a step uses the phase of the step's start.
  const auto hold_phase = [&](const StateVector& s) {
    if (karnopp) dynamics_.hold_karnopp_phase(friction.karnopp_phase(s[kV]));
  };
  StateVector trial = s_;
  StateVector f_end, rates_end;
  hold_phase(s_);
  etd_rk4_step(dynamics_, t_s, h_s, trial, f_start_, rates_start_);
  dynamics_.project(trial);
  hold_phase(trial);
  dynamics_.derivative_and_stiff_rates(t_s + h_s, trial, f_end, rates_end);
  ++fast_steps_;
  double change = rate_change(rates_start_, rates_end);
  if (karnopp) {
    // A step that leaves its Karnopp phase (enters, leaves or jumps over the stick band) is
    // redone in substeps whose velocity change fits into the band.
    if (friction.karnopp_phase(trial[kV]) != friction.karnopp_phase(s_[kV])) {
      const double band = friction.karnopp_stick_band_m_per_s();
      change = std::max(change, kMaxRateChange * std::abs(trial[kV] - s_[kV]) / band);
    }
  }
  // An end-stop impact lasts about pi/omega_stop (0.4 ms for the bare dsnu25): a step that
  // touches a stop with the piston moving is resolved with omega_stop*h <= 0.2. Resting on a
  // stop (v ~ 0) needs no substeps.
  const auto in_contact = [stroke](const StateVector& s) { return s[kX] < 0.0 || s[kX] > stroke; };
  const bool impact = (in_contact(s_) || in_contact(trial)) &&
                      (in_contact(s_) != in_contact(trial) ||
                       std::max(std::abs(s_[kV]), std::abs(trial[kV])) > kRestingSpeedMPerS);
  const long contact_split = impact ? static_cast<long>(std::ceil(h_s * contact_omega_ / 0.2)) : 1;
  if (change > kMaxRateChange || contact_split > 1 || !plausible(trial, supply, stroke)) {
    long split = std::clamp(
        std::max(static_cast<long>(std::ceil(2.0 * change / kMaxRateChange)), contact_split), 4L,
        kMaxSplit);
    for (int attempt = 0; attempt < 2; ++attempt) {
      trial = s_;
      f_end = f_start_;
      rates_end = rates_start_;
      const double hs = h_s / static_cast<double>(split);
      for (long j = 0; j < split; ++j) {
        const double tj = t_s + static_cast<double>(j) * hs;
        hold_phase(trial);
        etd_rk4_step(dynamics_, tj, hs, trial, f_end, rates_end);
        dynamics_.project(trial);
        hold_phase(trial);
        dynamics_.derivative_and_stiff_rates(tj + hs, trial, f_end, rates_end);
        ++fast_steps_;
      }
      if (plausible(trial, supply, stroke)) break;
      split = kMaxSplit;
    }
    if (!plausible(trial, supply, stroke)) return;  // keep the last good state, never a NaN
  }
  s_ = trial;
  f_start_ = f_end;
  rates_start_ = rates_end;
}

void AxisModel::advance(double dt_s, const ActuatorCommand& command) {
  // A copied model starts with only the capacity its samples needed: restore it once.
  if (substeps_.capacity() < kMaxSubstepSamples) substeps_.reserve(kMaxSubstepSamples);
  substeps_.clear();
  substeps_.push_back(PositionSample{state_.time_s, state_.x_m});
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return;
  command_ = command;
  // A disconnected valve sees no command: its spool springs to the centre.
  dynamics_.set_proportional_command(
      params_.wiring.valve_disconnected
          ? 0.0
          : ProportionalValve::normalized_command(command.valve_volts));
  OnOffValves& onoff = dynamics_.onoff_valves();
  onoff.command(params_.wiring.valve_disconnected ? std::uint8_t{0} : command.onoff_mask,
                state_.time_s);

  const double t_end_s = state_.time_s + dt_s;
  while (state_.time_s < t_end_s) {
    // The on/off valves switch at known instants: integrate up to each, never across.
    const double t1_s = std::min(t_end_s, onoff.next_switch_after(state_.time_s));
    advance_segment(t1_s);
    state_.time_s = t1_s;
  }
  onoff.forget_before(t_end_s);
  store_state_vector();
  for (int i = 0; i < OnOffValves::kValves; ++i) {
    state_.onoff_opening[i] = onoff.opening(i, t_end_s);
  }
}

AxisOutputs AxisModel::outputs() const {
  StateVector ds{};
  DynamicsDiagnostics d;
  dynamics_.derivative(state_.time_s, s_, ds, &d);
  AxisOutputs out;
  out.acceleration_m_s2 = d.acceleration_m_s2;
  out.friction_force_n = d.friction_force_n;
  out.end_stop_force_n = d.end_stop_force_n;
  out.mdot_a_kg_s = d.mdot_a_kg_s;
  out.mdot_b_kg_s = d.mdot_b_kg_s;
  out.mdot_supply_kg_s = d.mdot_supply_kg_s;
  return out;
}

}  // namespace servopneu::plant
