#pragma once
// The end-game's lurches (product_smc.hpp, smc_endgame.hpp): a piston stuck a few counts short
// of the target after the profile is pushed on by the creep in pre-sliding until the seal lets
// go at static friction; the excess over Coulomb friction then carries it 0.3-0.5 mm past the
// target in about 10 ms (dsnu25, 0 kg, 1 mm move: stuck at 30.964 mm with 24.1 N of friction,
// 31.39 mm 10 ms later). What the law can do about the length of that lurch is act sooner and
// have less flow building force while it starts. Two parts, each switchable:
//
// - first counts (LurchFirstCountsParams): the breakaway pulse (smc_breakaway_pulse.hpp)
//   is fired from the reading itself: a step of at least step_counts counts towards the
//   target in one tick is a lurch's start (the creep in pre-sliding moves the reading one count
//   at a time, 1-3 mm/s), while the filtered speed estimate the pulse watches otherwise trails
//   the step by a tick or two of the 10 ms lurch;
// - count-sized creep (CountCreepParams): near the target the creep's command (rate and bound)
//   is scaled down with the error in counts, factor clamp(|e| / (counts * count), min_factor, 1):
//   at breakaway the spool is then less far open towards the target, so less air keeps
//   building force while the lurch starts and the reversal reaches the chambers sooner.
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

template <typename Real = float>
struct LurchFirstCountsParams {
  // On since 2026-12-24 (docs/product-law-log.md, "The first counts on by default"): the
  // full grids pass more moves (91.1 -> 91.6 % without pressure sensors, 90.5 -> 90.9 % with
  // them; moves above 0.5 mm 57 -> 51, 51 -> 49), and so does a PLC's day offline (1473 ->
  // 1492 of 1600). It loses one of the quick grid's 48, a limit cycle of 0.2-0.5 mm lurches
  // across the target either way, which the law without it leaves only by chance.
  bool enabled = true;
  // A step of the reading of at least this many counts in one tick, towards the target, fires
  // the breakaway pulse (at least 1.5: a single count's step is the creep's own).
  Real step_counts = Real(2);
};

template <typename Real>
constexpr bool valid(const LurchFirstCountsParams<Real>& p) {
  return p.step_counts >= Real(1.5) && p.step_counts < Real(1e4);
}

template <typename Real = float>
struct CountCreepParams {
  // Off: it cuts the overshoots (moves above 0.5 mm 57 -> 44 without pressure sensors) but
  // leaves more pistons stuck a few counts off (pass 91.1 -> 84.9 %; docs/control.md, "The
  // end-game's lurches").
  bool enabled = false;
  // The creep is at full strength from this error on, counts.
  Real full_counts = Real(10);
  // The least factor on the creep (at the target), so that a piston a count off still breaks
  // away, -.
  Real min_factor = Real(0.3);
  // Only this long after the profile's end, s (0: always): a piston the slow creep has not
  // freed by then gets the full creep, so that it still settles within the move (with the
  // scale for the whole end-game the moves that settled late, 0.9-1.3 s after the profile,
  // no longer settled in the product grids' runs).
  Real slow_time_s = Real(0);
};

template <typename Real>
constexpr bool valid(const CountCreepParams<Real>& p) {
  return p.full_counts > Real(0) && p.full_counts < Real(1e4) && p.min_factor > Real(0) &&
         p.min_factor <= Real(1) && p.slow_time_s >= Real(0) && p.slow_time_s < Real(100);
}

// The speed the breakaway pulse is given this tick: the filtered estimate v_m_s, or, when the
// reading stepped by step_counts or more this tick (step_m) towards the target (e_before_m: the
// error from the reading the tick before), the reading's own speed step_m / dt_s if it is the
// larger. Non-finite or degenerate inputs give v_m_s back.
template <typename Real>
constexpr Real first_counts_speed(const LurchFirstCountsParams<Real>& p, Real v_m_s, Real step_m,
                                  Real e_before_m, Real count_m, Real dt_s) {
  constexpr Real kRounding = Real(0.01);  // counts: float rounding of the readings' difference
  if (!p.enabled || !(count_m > Real(0)) || !(dt_s > Real(0))) return v_m_s;
  if (!(magnitude(step_m) >= (p.step_counts - kRounding) * count_m) ||
      !(step_m * e_before_m > Real(0)))
    return v_m_s;
  const Real reading_m_s = step_m / dt_s;
  if (!(magnitude(reading_m_s) > magnitude(v_m_s)) || !(magnitude(reading_m_s) < Real(1e3)))
    return v_m_s;
  return reading_m_s;
}

// The factor on the creep command for the error e_m (from the reading), since_profile_s after
// the profile's end; 1 when off.
template <typename Real>
constexpr Real count_creep_factor(const CountCreepParams<Real>& p, Real e_m, Real count_m,
                                  Real since_profile_s = Real(0)) {
  if (!p.enabled || !(count_m > Real(0))) return Real(1);
  if (p.slow_time_s > Real(0) && !(since_profile_s < p.slow_time_s)) return Real(1);
  const Real counts = magnitude(e_m) / count_m;
  if (!(counts == counts)) return p.min_factor;  // NaN: the weakest creep
  return clamp(counts / p.full_counts, p.min_factor, Real(1));
}

}  // namespace servopneu::fw::control
