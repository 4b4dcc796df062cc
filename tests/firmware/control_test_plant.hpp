#pragma once
// A small discrete test plant for the control-law tests: the first-order-plus-integrator
// shape of a valve-driven cylinder (u -> velocity lag -> position), optionally with a
// command dead band (valve overlap + static friction) and a constant disturbance.
// It is a test fixture, not the physics twin: it only has to be simple and exact.
#include <array>
#include <cmath>
#include <cstddef>
#include <iterator>
#include <limits>

#include "firmware/control/control_input.hpp"

namespace servopneu::test {

struct TestPlant {
  double gain_m_s = 0.75;      // steady speed at u = 1
  double tau_s = 0.03;         // velocity lag
  double dead_band = 0.0;      // |u| below which the piston does not move
  double disturbance_u = 0.0;  // constant load, in units of u (gravity, spring preload)
  double dt_s = 0.002;
  double y_m = 0.0;
  double v_m_s = 0.0;
  double a_m_s2 = 0.0;

  void step(double u) {
    double drive = u + disturbance_u;
    if (std::fabs(drive) <= dead_band) {
      drive = 0.0;
    } else {
      drive -= (drive > 0 ? dead_band : -dead_band);
    }
    // Exact discretization of the velocity lag for a held input.
    const double a = std::exp(-dt_s / tau_s);
    const double v_next = a * v_m_s + (1.0 - a) * gain_m_s * drive;
    a_m_s2 = (v_next - v_m_s) / dt_s;
    y_m += 0.5 * (v_m_s + v_next) * dt_s;
    v_m_s = v_next;
  }

  // The dsnu25 twin's small-signal behaviour near the closed centre (docs/control.md:
  // about 6 m/s per unit command with the MPYE-5-1/8-HF valve), which the laws' default
  // gains are for. The default-constructed plant is a slower axis (0.75 m/s at u = 1).
  static TestPlant dsnu25_like() {
    TestPlant p;
    p.gain_m_s = 6.0;
    return p;
  }

  template <typename Real>
  fw::ControlInput<Real> input(double y_d, double y_d_dot = 0.0, double y_d_ddot = 0.0) const {
    fw::ControlInput<Real> in;
    in.dt_s = static_cast<Real>(dt_s);
    in.y_d_m = static_cast<Real>(y_d);
    in.y_d_dot_m_s = static_cast<Real>(y_d_dot);
    in.y_d_ddot_m_s2 = static_cast<Real>(y_d_ddot);
    in.y_m = static_cast<Real>(y_m);
    in.v_m_s = static_cast<Real>(v_m_s);
    in.a_m_s2 = static_cast<Real>(a_m_s2);
    in.e_m = static_cast<Real>(y_d - y_m);
    in.e_dot_m_s = static_cast<Real>(y_d_dot - v_m_s);
    in.e_ddot_m_s2 = static_cast<Real>(y_d_ddot - a_m_s2);
    return in;
  }
};

// Deterministic pseudo-random numbers for the "random finite input" tests.
struct TestRandom {
  unsigned long long state = 0x9E3779B97F4A7C15ull;
  double uniform() {  // [0, 1)
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    return static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
  }
  double symmetric(double scale) { return scale * (2.0 * uniform() - 1.0); }

  // A finite input of wildly varying magnitude (1e-6 .. 1e6), as a fuzzer would.
  template <typename Real>
  fw::ControlInput<Real> input() {
    const auto r = [this] {
      const double magnitude = std::pow(10.0, symmetric(6.0));
      return static_cast<Real>(symmetric(magnitude));
    };
    fw::ControlInput<Real> in;
    in.dt_s = static_cast<Real>(0.002);
    in.y_d_m = r();
    in.y_d_dot_m_s = r();
    in.y_d_ddot_m_s2 = r();
    in.y_m = r();
    in.v_m_s = r();
    in.a_m_s2 = r();
    in.e_m = r();
    in.e_dot_m_s = r();
    in.e_ddot_m_s2 = r();
    in.has_pressures = uniform() < 0.5;
    in.pa_pa = static_cast<Real>(1e5 + 6e5 * uniform());
    in.pb_pa = static_cast<Real>(1e5 + 6e5 * uniform());
    return in;
  }

  // As input(), but one in 16 has a NaN or an infinity in one field (the period
  // included): a law must refuse such a tick without letting it into its state.
  template <typename Real>
  fw::ControlInput<Real> input_sometimes_non_finite() {
    fw::ControlInput<Real> in = input<Real>();
    if (uniform() >= 1.0 / 16.0) return in;
    Real* fields[] = {&in.dt_s,      &in.y_d_m,       &in.y_d_dot_m_s, &in.y_d_ddot_m_s2,
                      &in.y_m,       &in.v_m_s,       &in.a_m_s2,      &in.e_m,
                      &in.e_dot_m_s, &in.e_ddot_m_s2, &in.pa_pa,       &in.pb_pa};
    const double which = uniform();
    const Real bad = which < 1.0 / 3.0   ? std::numeric_limits<Real>::quiet_NaN()
                     : which < 2.0 / 3.0 ? std::numeric_limits<Real>::infinity()
                                         : -std::numeric_limits<Real>::infinity();
    const auto field = static_cast<std::size_t>(uniform() * std::size(fields));
    *fields[field] = bad;
    if (field >= 10) in.has_pressures = true;
    return in;
  }
};

// The mean command of the last 100 of 500 ticks at a steady error e (piston at rest,
// demand still): whatever a law has been through, it must still push towards the target.
template <typename Real, typename Law>
Real steady_response(Law& law, Real e_m) {
  fw::ControlInput<Real> in;
  in.dt_s = static_cast<Real>(0.002);
  in.y_d_m = e_m;
  in.e_m = e_m;
  Real sum = 0;
  for (int k = 0; k < 500; ++k) {
    const Real u = law.update(in);
    if (k >= 400) sum += u;
  }
  return sum / Real(100);
}

template <typename Real, std::size_t N>
bool all_finite(const std::array<Real, N>& a) {
  for (const Real x : a)
    if (!std::isfinite(x)) return false;
  return true;
}

// A law's input for a position reading against the demand, the error as the unit forms
// it (e = y_d - y) at the unit's 2 ms period; speed and acceleration of the demand at rest.
inline fw::ControlInput<float> reading(float y_m, float y_d_m) {
  fw::ControlInput<float> in;
  in.y_m = y_m;
  in.y_d_m = y_d_m;
  in.e_m = y_d_m - y_m;
  return in;
}

}  // namespace servopneu::test
