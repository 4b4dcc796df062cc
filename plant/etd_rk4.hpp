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
// (>= 0; the caller evaluates them, typically as the previous step's end values).
// System: void derivative(double t, const std::array<double,N>& s, std::array<double,N>& ds)
template <class System, std::size_t N>
void etd_rk4_step(const System& system, double t_s, double h_s, std::array<double, N>& s,
                  const std::array<double, N>& f_start, const std::array<double, N>& lambda) {
  using Vec = std::array<double, N>;
  Vec nu = f_start;
  Vec na, nb, nc, a, b, c;
  // Per component: exp(-lambda h/2), h/2*phi1(-lambda h/2), exp(-lambda h) and the final
  // weights; the non-stiff components (lambda = 0) keep the Runge-Kutta values.
  Vec e_half, h_half_phi, e_full, w1, w23, w4;
  e_half.fill(1.0);
  h_half_phi.fill(0.5 * h_s);
  e_full.fill(1.0);
  w1.fill(h_s / 6.0);
  w23.fill(h_s / 3.0);
  w4.fill(h_s / 6.0);
  for (std::size_t i = 0; i < N; ++i) {
    if (lambda[i] == 0.0) continue;
    const double z = -lambda[i] * h_s;
    // exp by the same series where it is short (the usual case: a slow chamber).
    const double e_half_i =
        std::abs(z) < detail::kSeriesBelow ? detail::phi_series<0>(0.5 * z) : std::exp(0.5 * z);
    const EtdPhi p = etd_phi_with_exp(z, e_half_i * e_half_i);
    e_half[i] = e_half_i;
    h_half_phi[i] = 0.5 * h_s * etd_phi1_with_exp(0.5 * z, e_half_i);
    e_full[i] = p.e;
    w1[i] = h_s * (p.phi1 - 3.0 * p.phi2 + 4.0 * p.phi3);
    w23[i] = h_s * (2.0 * p.phi2 - 4.0 * p.phi3);
    w4[i] = h_s * (4.0 * p.phi3 - p.phi2);
  }

  const auto remainder = [&](double t, const Vec& u, Vec& n) {
    system.derivative(t, u, n);
    for (std::size_t i = 0; i < N; ++i) n[i] += lambda[i] * u[i];
  };
  const double t_half = t_s + 0.5 * h_s;
  for (std::size_t i = 0; i < N; ++i) nu[i] += lambda[i] * s[i];
  for (std::size_t i = 0; i < N; ++i) a[i] = e_half[i] * s[i] + h_half_phi[i] * nu[i];
  remainder(t_half, a, na);
  for (std::size_t i = 0; i < N; ++i) b[i] = e_half[i] * s[i] + h_half_phi[i] * na[i];
  remainder(t_half, b, nb);
  for (std::size_t i = 0; i < N; ++i) {
    c[i] = e_half[i] * a[i] + h_half_phi[i] * (2.0 * nb[i] - nu[i]);
  }
  remainder(t_s + h_s, c, nc);
  for (std::size_t i = 0; i < N; ++i) {
    s[i] = e_full[i] * s[i] + w1[i] * nu[i] + w23[i] * (na[i] + nb[i]) + w4[i] * nc[i];
  }
}

}  // namespace servopneu::plant
