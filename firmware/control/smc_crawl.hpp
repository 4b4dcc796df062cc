#pragma once
// Crawl approach of the product law's end-game (product_smc.hpp): after the profile the
// sliding line asks for at least a small constant speed towards the target, so that the
// piston reaches it still sliding instead of sticking short and breaking away again.
//
// Why (docs/product-law-log.md, "Creep pause and crawl approach"): the line's speed lambda*e falls
// to zero with the error, so the piston slows into the seal's Stribeck region (below about 20 mm/s
// the steady friction rises as the speed falls, to the static force at rest) and sticks a few
// tenths of a millimetre short. From there every way on is a breakaway at static friction,
// and the force stored above Coulomb friction lurches the light axes 0.3-0.5 mm past
// (dsnu25, 0 kg, 7 bar, 100 -> 99 mm: stuck at 99.24 mm, then lurches of 0.3 mm either
// side to the run's end). Sliding at the crawl speed the friction is near its minimum and
// the chamber force balances it; with the valve closed on the target count (the hold) the
// friction rises to its static value as the piston slows and stops it within
// v^2 / (2 a), a = decel_fraction * F_c / M from the model.
//
// The floor is the speed from which that deceleration stops the piston on the target,
// bounded by speed_m_s: sqrt(2 a (|e| - band)) (so a heavy axis, which friction stops slowly, is
// asked for less), and the hold's prediction of where the piston stops uses the same
// stopping distance while the piston crawls (crawl_stop_lead_s).
#include <cmath>

#include "firmware/control/pneumatic_axis_model.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct CrawlParams {
  bool enabled = false;
  Real speed_m_s = Real(0.025);     // the crawl speed, above the seal's Stribeck region
  Real decel_fraction = Real(0.3);  // stopping deceleration, of F_c / M (the model's)
  // Within this many counts of the target no floor: the floor rises from 0 at its edge,
  // so that it does not switch by twice the crawl speed as the reading crosses the
  // target (a relay that rang the light dnc32 into its end stop).
  Real band_counts = Real(2);
};

template <typename Real>
constexpr bool valid(const CrawlParams<Real>& p) {
  return p.speed_m_s >= Real(0) && p.speed_m_s < Real(10) && p.decel_fraction > Real(0) &&
         p.decel_fraction <= Real(100) && p.band_counts >= Real(0) && p.band_counts < Real(1e6);
}

// Deceleration of a crawling piston with the valve closed, from the model.
template <typename Real>
Real crawl_decel_m_s2(const CrawlParams<Real>& p, const PneumaticAxisModel<Real>& m) {
  return p.decel_fraction * m.friction_n / m.moving_mass_kg;
}

// The least speed the line asks for towards the target at error e_m (0 when off or within
// band_counts of count_m).
template <typename Real>
Real crawl_speed_m_s(const CrawlParams<Real>& p, const PneumaticAxisModel<Real>& m, Real e_m,
                     Real count_m) {
  const Real beyond_m = std::fabs(e_m) - p.band_counts * count_m;
  if (!p.enabled || !(beyond_m > Real(0))) return Real(0);
  const Real v = std::sqrt(Real(2) * crawl_decel_m_s2(p, m) * beyond_m);
  return v < p.speed_m_s ? v : p.speed_m_s;
}

// The hold's lead (EndgameParams::stop_lead_s) while the piston crawls: the time that makes
// v * lead the stopping distance v^2 / (2 a); at most stop_lead_s, and stop_lead_s when the
// piston is faster than twice the crawl speed (the end of the primary move) or when off.
template <typename Real>
Real crawl_stop_lead_s(const CrawlParams<Real>& p, const PneumaticAxisModel<Real>& m, Real v_m_s,
                       Real stop_lead_s) {
  const Real speed = std::fabs(v_m_s);
  if (!p.enabled || speed > Real(2) * p.speed_m_s) return stop_lead_s;
  const Real lead_s = speed / (Real(2) * crawl_decel_m_s2(p, m));
  return lead_s < stop_lead_s ? lead_s : stop_lead_s;
}

}  // namespace servopneu::fw::control
