// Noise/lag trade-off of the estimators on quantized signals (docs/estimation.md).
// For every estimator and setting, on a quantized sine it prints the RMS velocity and
// acceleration errors, the lag that best aligns the estimate with the true derivative
// and the RMS error left once that lag is removed (the noise); on a quantized position
// step it prints the position lag (90 % rise) and the spurious velocity peak.
// Real = float, the firmware's type; the analysis itself is in double.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "firmware/estimation/estimator.hpp"

namespace {

using servopneu::fw::estimation::Estimate;
using servopneu::fw::estimation::Estimator;
using servopneu::fw::estimation::EstimatorConfig;
using servopneu::fw::estimation::EstimatorKind;
using servopneu::fw::estimation::LevantDiscretization;

constexpr double kDt = 0.002;
constexpr double kMaxLag_s = 0.05;  // a lag printed as 50.0 ms means "50 ms or more"

double quantize(double y_m, double q_m) {
  return std::round(y_m / q_m) * q_m;
}

struct Setting {
  std::string label;
  EstimatorConfig<float> cfg;
};

std::vector<Setting> settings(double quantum_m) {
  std::vector<Setting> out;
  EstimatorConfig<float> base;
  base.kalman.quantum_m = static_cast<float>(quantum_m);
  auto add = [&](std::string label, auto change) {
    EstimatorConfig<float> c = base;
    change(c);
    out.push_back({std::move(label), c});
  };
  add("backward_difference", [](auto& c) { c.kind = EstimatorKind::backward_difference; });
  for (auto disc : {LevantDiscretization::explicit_taylor, LevantDiscretization::implicit})
    for (float l : {30.f, 100.f, 500.f, 2000.f})
      add(std::string(disc == LevantDiscretization::implicit ? "levant implicit"
                                                             : "levant explicit") +
              " L=" + std::to_string(static_cast<int>(l)),
          [l, disc](auto& c) {
            c.kind = EstimatorKind::levant;
            c.levant.lipschitz_m_s3 = l;
            c.levant.discretization = disc;
          });
  for (float th : {0.6f, 0.7f, 0.85f})
    add("alpha_beta_gamma theta=" + std::to_string(th).substr(0, 4), [th](auto& c) {
      c.kind = EstimatorKind::alpha_beta_gamma;
      c.alpha_beta_gamma.theta = th;
    });
  for (float q : {1e2f, 5e2f, 1e4f})
    add("kalman q=" + std::to_string(static_cast<int>(q)), [q](auto& c) {
      c.kind = EstimatorKind::kalman;
      c.kalman.jerk_psd_m2_s5 = q;
    });
  return out;
}

struct Series {
  std::vector<double> v, a;
};

// Runs the estimator on a quantized signal and keeps the estimates.
template <typename Signal>
Series run(const EstimatorConfig<float>& cfg, double q_m, Signal y_of_t, int ticks) {
  Estimator<float> est(cfg);
  est.reset(static_cast<float>(quantize(y_of_t(0.0), q_m)));
  Series s;
  for (int k = 1; k <= ticks; ++k) {
    const Estimate<float> e =
        est.update(static_cast<float>(quantize(y_of_t(k * kDt), q_m)), static_cast<float>(kDt));
    s.v.push_back(e.v_m_s);
    s.a.push_back(e.a_m_s2);
  }
  return s;
}

struct LagFit {
  double rms, lag_s, rms_after_lag;
};

// RMS of est(t_k) - truth(t_k - lag) over ticks from `first`, minimized over lag.
template <typename Truth>
LagFit fit_lag(const std::vector<double>& est, Truth truth, int first) {
  auto rms_at = [&](double lag) {
    double sum = 0;
    int n = 0;
    for (std::size_t k = first; k < est.size(); ++k, ++n) {
      const double d = est[k] - truth((k + 1) * kDt - lag);
      sum += d * d;
    }
    return std::sqrt(sum / n);
  };
  LagFit fit{rms_at(0), 0, rms_at(0)};
  for (double lag = 0; lag <= kMaxLag_s; lag += 0.0001) {
    const double r = rms_at(lag);
    if (r < fit.rms_after_lag) fit = {fit.rms, lag, r};
  }
  return fit;
}

void sine_table(double q_m, double amp_m, double f_hz) {
  const double w = 2 * std::numbers::pi * f_hz;
  auto y = [&](double t) { return 0.1 + amp_m * std::sin(w * t); };
  auto v = [&](double t) { return amp_m * w * std::cos(w * t); };
  auto a = [&](double t) { return -amp_m * w * w * std::sin(w * t); };
  std::printf(
      "\n## quantized sine: amplitude %.1f mm, %.1f Hz, quantum %.3f mm (v amplitude %.3f m/s, "
      "a amplitude %.2f m/s^2)\n\n",
      amp_m * 1e3, f_hz, q_m * 1e3, amp_m * w, amp_m * w * w);
  std::printf(
      "| estimator | v RMS err [mm/s] | v lag [ms] | v noise after lag [mm/s] | a RMS err "
      "[m/s^2] | a lag [ms] | a noise after lag [m/s^2] |\n|---|---|---|---|---|---|---|\n");
  const int ticks = static_cast<int>(4.0 / kDt);
  const int first = static_cast<int>(0.5 / kDt);
  for (const Setting& s : settings(q_m)) {
    const Series r = run(s.cfg, q_m, y, ticks);
    const LagFit fv = fit_lag(r.v, v, first);
    const LagFit fa = fit_lag(r.a, a, first);
    std::printf("| %s | %.3f | %.1f | %.3f | %.3f | %.1f | %.3f |\n", s.label.c_str(), fv.rms * 1e3,
                fv.lag_s * 1e3, fv.rms_after_lag * 1e3, fa.rms, fa.lag_s * 1e3, fa.rms_after_lag);
  }
}

void step_table(double q_m, double step_m) {
  std::printf("\n## quantized position step of %.3f mm at rest, quantum %.3f mm\n\n", step_m * 1e3,
              q_m * 1e3);
  std::printf("(\"never\": still above the threshold 0.9 s after the step)\n\n");
  std::printf(
      "| estimator | v peak [mm/s] | v settles below 1 mm/s after [ms] | a peak [m/s^2] | a "
      "settles below 0.1 m/s^2 after [ms] |\n|---|---|---|---|---|\n");
  const double t_step = 0.1;
  auto y = [&](double t) { return 0.1 + (t >= t_step ? step_m : 0.0); };
  const int ticks = static_cast<int>(1.0 / kDt);
  for (const Setting& s : settings(q_m)) {
    const Series r = run(s.cfg, q_m, y, ticks);
    double v_peak = 0, a_peak = 0, v_settle = 0, a_settle = 0;
    for (int k = 0; k < ticks; ++k) {
      const double t = (k + 1) * kDt;
      v_peak = std::max(v_peak, std::fabs(r.v[k]));
      a_peak = std::max(a_peak, std::fabs(r.a[k]));
      if (std::fabs(r.v[k]) >= 1e-3) v_settle = t - t_step + kDt;
      if (std::fabs(r.a[k]) >= 0.1) a_settle = t - t_step + kDt;
    }
    // Still above the threshold at the end of the window: it never settles (limit cycle).
    const double window_ms = (ticks * kDt - t_step) * 1e3;
    auto settle = [&](double t_s) {
      return t_s * 1e3 >= window_ms ? std::string("never") : std::to_string(int(t_s * 1e3 + 0.5));
    };
    std::printf("| %s | %.1f | %s | %.1f | %s |\n", s.label.c_str(), v_peak * 1e3,
                settle(v_settle).c_str(), a_peak, settle(a_settle).c_str());
  }
}

}  // namespace

int main() {
  std::printf("# Estimator noise/lag trade-off (dt = 2 ms, Real = float)\n");
  for (double q : {1e-5, 1e-6}) {
    sine_table(q, 0.010, 2.0);
    sine_table(q, 0.002, 8.0);
  }
  for (double q : {1e-5, 1e-6}) step_table(q, 1e-3);
  return 0;
}
