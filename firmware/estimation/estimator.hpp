#pragma once
// One estimator object the unit holds, whichever method is selected: every method lives
// in it (fixed memory, a few dozen floats), one runs per tick. Selecting a method seeds it
// with the last estimate, so that a switch makes neither y nor v jump.
#include <cstdint>

#include "firmware/estimation/alpha_beta_gamma.hpp"
#include "firmware/estimation/backward_difference.hpp"
#include "firmware/estimation/estimate.hpp"
#include "firmware/estimation/kalman_ca.hpp"
#include "firmware/estimation/levant_differentiator.hpp"

namespace servopneu::fw::estimation {

enum class EstimatorKind : std::uint8_t {
  backward_difference,  // the thesis's first and second backward differences
  levant,               // robust exact differentiator, second order
  alpha_beta_gamma,     // fixed-gain constant-acceleration tracker
  kalman,               // 3-state constant-acceleration Kalman filter
};

inline constexpr EstimatorKind kEstimatorKinds[] = {
    EstimatorKind::backward_difference, EstimatorKind::levant, EstimatorKind::alpha_beta_gamma,
    EstimatorKind::kalman};

constexpr const char* name(EstimatorKind kind) {
  switch (kind) {
    case EstimatorKind::backward_difference:
      return "backward_difference";
    case EstimatorKind::levant:
      return "levant";
    case EstimatorKind::alpha_beta_gamma:
      return "alpha_beta_gamma";
    case EstimatorKind::kalman:
      return "kalman";
  }
  return "?";
}

template <typename Real = float>
struct EstimatorConfig {
  EstimatorKind kind = EstimatorKind::backward_difference;
  LevantConfig<Real> levant{};
  AlphaBetaGammaConfig<Real> alpha_beta_gamma{};
  KalmanConfig<Real> kalman{};
};

template <typename Real = float>
class Estimator {
 public:
  Estimator() { configure(EstimatorConfig<Real>{}); }
  explicit Estimator(const EstimatorConfig<Real>& cfg) { configure(cfg); }

  // Applies every method's parameters and selects cfg.kind, seeded with the last estimate.
  void configure(const EstimatorConfig<Real>& cfg) {
    levant_.configure(cfg.levant);
    abg_.configure(cfg.alpha_beta_gamma);
    kalman_.configure(cfg.kalman);
    select(cfg.kind);
  }

  void select(EstimatorKind kind) {
    kind_ = kind;
    seed(last_);
  }
  EstimatorKind kind() const { return kind_; }

  void reset(Real y0_m) { seed({y0_m, Real(0), Real(0)}); }

  void seed(const Estimate<Real>& x) {
    backward_.seed(x);
    levant_.seed(x);
    abg_.seed(x);
    kalman_.seed(x);
    last_ = x;
  }

  Estimate<Real> update(Real y_meas_m, Real dt_s) {
    switch (kind_) {
      case EstimatorKind::backward_difference:
        last_ = backward_.update(y_meas_m, dt_s);
        break;
      case EstimatorKind::levant:
        last_ = levant_.update(y_meas_m, dt_s);
        break;
      case EstimatorKind::alpha_beta_gamma:
        last_ = abg_.update(y_meas_m, dt_s);
        break;
      case EstimatorKind::kalman:
        last_ = kalman_.update(y_meas_m, dt_s);
        break;
    }
    return last_;
  }

  const Estimate<Real>& last() const { return last_; }

 private:
  EstimatorKind kind_ = EstimatorKind::backward_difference;
  BackwardDifference<Real> backward_{};
  LevantDifferentiator<Real> levant_{};
  AlphaBetaGamma<Real> abg_{};
  KalmanCA<Real> kalman_{};
  Estimate<Real> last_{};
};

}  // namespace servopneu::fw::estimation
