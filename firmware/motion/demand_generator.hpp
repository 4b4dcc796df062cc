#pragma once
// The demand the unit follows, whichever kind is selected: step (the thesis's
// experiments), trapezoid, jerk-limited S-curve (CiA 402 profile position), or a sine for
// tracking. Every kind lives in the object (fixed memory); the selected one is sampled.
// A new target always starts from the present demand state, so a set-point changed
// during a move (CiA 402 "change set immediately") continues without a jump.
// Time is kept in whole microseconds: a float sum of 2 ms steps would drift by
// milliseconds within minutes.
#include <cmath>
#include <cstdint>
#include <limits>

#include "firmware/motion/demand.hpp"
#include "firmware/motion/scurve_profile.hpp"
#include "firmware/motion/sine_demand.hpp"
#include "firmware/motion/trapezoid_profile.hpp"

namespace servopneu::fw::motion {

enum class DemandKind : std::uint8_t { step, trapezoid, scurve, sine };

inline constexpr DemandKind kDemandKinds[] = {DemandKind::step, DemandKind::trapezoid,
                                              DemandKind::scurve, DemandKind::sine};

constexpr const char* name(DemandKind kind) {
  switch (kind) {
    case DemandKind::step:
      return "step";
    case DemandKind::trapezoid:
      return "trapezoid";
    case DemandKind::scurve:
      return "scurve";
    case DemandKind::sine:
      return "sine";
  }
  return "?";
}

template <typename Real = float>
struct DemandConfig {
  DemandKind kind = DemandKind::scurve;
  MotionLimits<Real> limits{};
  SineConfig<Real> sine{};
};

template <typename Real = float>
class DemandGenerator {
 public:
  DemandGenerator() = default;
  explicit DemandGenerator(const DemandConfig<Real>& cfg) : cfg_(cfg) {}

  // New parameters apply from the next move_to(); the running move is not replanned.
  void configure(const DemandConfig<Real>& cfg) { cfg_ = cfg; }
  const DemandConfig<Real>& config() const { return cfg_; }
  DemandKind kind() const { return active_; }

  // At rest at y (enable, fault reset, homing): the demand holds the present position.
  void hold(Real y_m) {
    active_ = DemandKind::step;
    step_target_m_ = y_m;
    elapsed_us_ = 0;
  }

  // A new target from the present demand state (for a sine: the centre is the present
  // demanded position and the target is ignored).
  void move_to(Real target_m) { move_to_from(current(), target_m); }

  void move_to_from(const Demand<Real>& from, Real target_m) {
    active_ = cfg_.kind;
    elapsed_us_ = 0;
    switch (active_) {
      case DemandKind::step:
        step_target_m_ = target_m;
        break;
      case DemandKind::trapezoid:
        trapezoid_.plan(from, target_m, cfg_.limits);
        break;
      case DemandKind::scurve:
        scurve_.plan(from, target_m, cfg_.limits);
        break;
      case DemandKind::sine:
        sine_.start(from.y_m, cfg_.sine);
        break;
    }
  }

  // Advances by one tick and returns the demand at the new time.
  Demand<Real> update(Real dt_s) {
    if (dt_s > Real(0)) {
      // Saturates after ~71 min instead of wrapping, which would replay a finished move.
      const auto step_us = static_cast<std::uint32_t>(std::lround(dt_s * Real(1e6)));
      constexpr std::uint32_t max_us = std::numeric_limits<std::uint32_t>::max();
      elapsed_us_ = elapsed_us_ > max_us - step_us ? max_us : elapsed_us_ + step_us;
    }
    return current();
  }

  Demand<Real> current() const {
    if (active_ == DemandKind::sine)
      return sine_.at(static_cast<Real>(elapsed_us_ % sine_.period_us()) * Real(1e-6));
    return at(elapsed_s());
  }

  // The demand t seconds after the present move started.
  Demand<Real> at(Real t_s) const {
    switch (active_) {
      case DemandKind::step:
        break;
      case DemandKind::trapezoid:
        return trapezoid_.at(t_s);
      case DemandKind::scurve:
        return scurve_.at(t_s);
      case DemandKind::sine:
        return sine_.at(t_s);
    }
    return {step_target_m_, Real(0), Real(0)};
  }

  Real elapsed_s() const { return static_cast<Real>(elapsed_us_) * Real(1e-6); }

  // Planned duration of the present move (0 for a step, endless for a sine).
  Real duration_s() const {
    switch (active_) {
      case DemandKind::step:
        break;
      case DemandKind::trapezoid:
        return trapezoid_.duration_s();
      case DemandKind::scurve:
        return scurve_.duration_s();
      case DemandKind::sine:
        return std::numeric_limits<Real>::infinity();
    }
    return Real(0);
  }

  // The demand has reached its target and rests there (never for a sine).
  bool done() const { return active_ != DemandKind::sine && elapsed_s() >= duration_s(); }

  Real target_m() const {
    switch (active_) {
      case DemandKind::step:
      case DemandKind::sine:
        break;
      case DemandKind::trapezoid:
        return trapezoid_.target_m();
      case DemandKind::scurve:
        return scurve_.target_m();
    }
    return step_target_m_;
  }

 private:
  DemandConfig<Real> cfg_{};
  DemandKind active_ = DemandKind::step;
  Real step_target_m_ = 0;
  std::uint32_t elapsed_us_ = 0;
  TrapezoidProfile<Real> trapezoid_{};
  SCurveProfile<Real> scurve_{};
  SineDemand<Real> sine_{};
};

}  // namespace servopneu::fw::motion
