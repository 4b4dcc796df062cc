#pragma once
// Fixed-step fourth-order exponential time differencing (Cox & Matthews 2002, J. Comput.
// Phys. 176, "ETDRK4") with a diagonal linear part: for each component i the system gives a
// rate lambda_i >= 0 (ds_i/dt = -lambda_i*s_i + N_i); the stiff linear part is integrated
// exactly, the remainder N by the fourth-order stages. With every lambda = 0 the scheme is an
// explicit fourth-order Runge-Kutta method. No allocation.
#include <array>
#include <cmath>
#include <cstddef>

namespace servopneu::plant {

// phi_1..phi_3 of z = -lambda*h <= 0 (phi_k(z) = sum_j z^j/(j+k)!), by series where the
// closed forms would cancel.
struct EtdPhi {
  double e = 1.0;  // exp(z)
  double phi1 = 1.0;
  double phi2 = 0.5;
  double phi3 = 1.0 / 6.0;
};

namespace detail {
// sum_{j<8} z^j/(j+k)! by Horner's rule; below 1e-12 relative for |z| < 0.2.
template <int K>
double phi_series(double z) {
  constexpr auto factorial = [](int n) {
    double f = 1.0;
    for (int i = 2; i <= n; ++i) f *= i;
    return f;
  };
  constexpr double c[8] = {1.0 / factorial(K),     1.0 / factorial(K + 1), 1.0 / factorial(K + 2),
                           1.0 / factorial(K + 3), 1.0 / factorial(K + 4), 1.0 / factorial(K + 5),
                           1.0 / factorial(K + 6), 1.0 / factorial(K + 7)};
  double sum = c[7];
  for (int j = 6; j >= 0; --j) sum = sum * z + c[j];
  return sum;
}
constexpr double kSeriesBelow = 0.2;  // where the closed forms would cancel
}  // namespace detail

inline EtdPhi etd_phi_with_exp(double z, double e) {
  EtdPhi p;
  p.e = e;
  if (std::abs(z) < detail::kSeriesBelow) {
    p.phi1 = detail::phi_series<1>(z);
    p.phi2 = detail::phi_series<2>(z);
    p.phi3 = detail::phi_series<3>(z);
  } else {
    const double inv_z = 1.0 / z;
    p.phi1 = (e - 1.0) * inv_z;
    p.phi2 = (p.phi1 - 1.0) * inv_z;
    p.phi3 = (p.phi2 - 0.5) * inv_z;
  }
  return p;
}

inline EtdPhi etd_phi(double z) {
  return etd_phi_with_exp(z, std::exp(z));
}

inline double etd_phi1_with_exp(double z, double e) {
  return std::abs(z) < detail::kSeriesBelow ? detail::phi_series<1>(z) : (e - 1.0) / z;
}

// One step from s at t_s, given the derivative f_start = f(t_s, s) and the rates lambda
// (>= 0; the caller evaluates them, typically as the previous step's end values). Only the
// components listed in System::kStiffComponents may have lambda != 0; the others take the
// plain Runge-Kutta weights without the exponential bookkeeping.
// System: void derivative(double t, const std::array<double,N>& s, std::array<double,N>& ds)
//         static constexpr std::array<std::size_t, K> kStiffComponents
// last_stage, if given, receives the fourth stage's nonlinear part N(t + h, c) (for the
// stiff components f + lambda*c): with the end's derivative it gives the embedded estimate
// of etd_rk4_error_estimate().
template <class System, std::size_t N>
void etd_rk4_step(const System& system, double t_s, double h_s, std::array<double, N>& s,
                  const std::array<double, N>& f_start, const std::array<double, N>& lambda,
                  std::array<double, N>* last_stage = nullptr) {
  using Vec = std::array<double, N>;
  constexpr auto stiff = System::kStiffComponents;
  constexpr std::size_t kStiff = stiff.size();
  struct Coefficients {
    double lambda, e_half, h_half_phi, e_full, w1, w23, w4, nu, s0;
  };
  std::array<Coefficients, kStiff> k{};
  for (std::size_t j = 0; j < kStiff; ++j) {
    const std::size_t i = stiff[j];
    const double z = -lambda[i] * h_s;
    // exp by the same series where it is short (the usual case: a slow chamber).
    const double e_half =
        std::abs(z) < detail::kSeriesBelow ? detail::phi_series<0>(0.5 * z) : std::exp(0.5 * z);
    const EtdPhi p = etd_phi_with_exp(z, e_half * e_half);
    k[j] = Coefficients{lambda[i],
                        e_half,
                        0.5 * h_s * etd_phi1_with_exp(0.5 * z, e_half),
                        p.e,
                        h_s * (p.phi1 - 3.0 * p.phi2 + 4.0 * p.phi3),
                        h_s * (2.0 * p.phi2 - 4.0 * p.phi3),
                        h_s * (4.0 * p.phi3 - p.phi2),
                        f_start[i] + lambda[i] * s[i],
                        s[i]};
  }

  const double hh = 0.5 * h_s;
  const double t_half = t_s + hh;
  Vec na, nb, nc, a, b, c;
  for (std::size_t i = 0; i < N; ++i) a[i] = s[i] + hh * f_start[i];
  for (std::size_t j = 0; j < kStiff; ++j) {
    a[stiff[j]] = k[j].e_half * k[j].s0 + k[j].h_half_phi * k[j].nu;
  }
  system.derivative(t_half, a, na);
  for (std::size_t j = 0; j < kStiff; ++j) na[stiff[j]] += k[j].lambda * a[stiff[j]];

  for (std::size_t i = 0; i < N; ++i) b[i] = s[i] + hh * na[i];
  for (std::size_t j = 0; j < kStiff; ++j) {
    b[stiff[j]] = k[j].e_half * k[j].s0 + k[j].h_half_phi * na[stiff[j]];
  }
  system.derivative(t_half, b, nb);
  for (std::size_t j = 0; j < kStiff; ++j) nb[stiff[j]] += k[j].lambda * b[stiff[j]];

  for (std::size_t i = 0; i < N; ++i) c[i] = a[i] + hh * (2.0 * nb[i] - f_start[i]);
  for (std::size_t j = 0; j < kStiff; ++j) {
    const std::size_t i = stiff[j];
    c[i] = k[j].e_half * a[i] + k[j].h_half_phi * (2.0 * nb[i] - k[j].nu);
  }
  system.derivative(t_s + h_s, c, nc);
  for (std::size_t j = 0; j < kStiff; ++j) nc[stiff[j]] += k[j].lambda * c[stiff[j]];
  if (last_stage != nullptr) *last_stage = nc;

  const double h6 = h_s / 6.0;
  for (std::size_t i = 0; i < N; ++i) {
    s[i] += h6 * (f_start[i] + 2.0 * (na[i] + nb[i]) + nc[i]);
  }
  for (std::size_t j = 0; j < kStiff; ++j) {
    const std::size_t i = stiff[j];
    s[i] = k[j].e_full * k[j].s0 + k[j].w1 * k[j].nu + k[j].w23 * (na[i] + nb[i]) + k[j].w4 * nc[i];
  }
}

// Local error estimate of the step just taken, per component: classical RK4 (c = 0, 1/2,
// 1/2, 1) has with the end's derivative as a fifth, first-same-as-last stage the embedded
// third-order weights (1/6, 1/3, 1/3, 0, 1/6) (the order conditions sum b = 1, b.c = 1/2,
// b.c^2 = 1/3, b.A.c = 1/6 hold), so y4 - y3 = h/6 (k4 - k5). For a stiff component the
// nonlinear parts N = f + lambda*s take the place of f (lambda of the step's start). The
// estimate is that of the third-order solution, so it bounds the kept fourth-order one.
template <std::size_t N>
double etd_rk4_error_component(double h_s, std::size_t i, const std::array<double, N>& last_stage,
                               const std::array<double, N>& s_end,
                               const std::array<double, N>& f_end,
                               const std::array<double, N>& lambda) {
  return h_s / 6.0 * std::abs(last_stage[i] - (f_end[i] + lambda[i] * s_end[i]));
}

}  // namespace servopneu::plant
