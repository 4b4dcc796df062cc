#pragma once
// The demand's clock held back while the piston sticks (product law, product_smc.hpp): the
// law follows the Profile Position demand replayed from a short record of its own samples,
// and that replay slows down, down to a stop, while the piston is at rest (below
// stuck_speed) and lags the replayed demand by more than lag_start in the move's direction
// (stopped at lag_stop). A piston that moves gets the clock at full rate: a moving piston
// that lags needs the error to be driven harder, and a held clock would slow it down to the
// line's lambda*lag. The replay never runs
// faster than the demand, so what the piston lost stays a delay of the whole profile (at
// most the record's length), not an error the line has to make up.
//
// Why (docs/product-law-log.md, "The demand's clock", 2026-12-24): a piston that starts from rest
// sticks 20-25 ms while the valve builds the force that frees the seal, and the profile
// runs on meanwhile (0.2 mm ahead on a 1 mm move at 29 mm/s). To make up that error the
// line asks for more than the profile's speed, and on the heavy axes the air spring's
// force, built while the piston lagged, throws it at 70 mm/s past the demand and 0.7 mm
// past the target of a 1 mm move (dnc32, 10 kg, 7 bar), the largest share of the
// overshoots within the profile. With the clock held, the error while stuck stays
// lag_stop, and after the breakaway the demand goes on from where the piston is.
//
// What the law sees: y_d, y_d' and y_d'' of the replay (the speed and acceleration scaled
// by the clock's rate, its own rate of change neglected), and e = y_d - y from them. The
// replay lags at most max_lag, and never more than the record's kDemandWarpRecordTicks
// samples (2 ms each).
#include <cmath>

#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"

namespace servopneu::fw::control {

inline constexpr int kDemandWarpRecordTicks = 128;  // 0.256 s at 2 ms

template <typename Real = float>
struct DemandWarpParams {
  // On by default since 2026-12-24: on product.toml + product_long.toml (incremental) the
  // moves with overshoot above 0.5 mm 89 -> 57, pass 89.1 -> 91.0 %, perturbed twins 80.1 ->
  // 85.9 % (docs/product-law-log.md, "The demand's clock", with every setting tried).
  bool enabled = true;
  Real lag_start_m = Real(0.00005);  // the clock slows from this lag on
  Real lag_stop_m = Real(0.0002);    // and stands still at this lag
  // The piston below this speed is stuck. 0.02: the speed estimate of a lurch's first tick
  // (5-15 mm/s) still counts as stuck, so the clock waits until the lurch has got going.
  Real stuck_speed_m_s = Real(0.02);
  // The most the replay falls behind, s (at most the record's length): a piston that a load
  // holds needs the error to grow until the force frees it, and a clock held for good would
  // leave it there.
  Real max_lag_s = Real(0.02);
};

template <typename Real>
constexpr bool valid(const DemandWarpParams<Real>& p) {
  return p.lag_start_m >= Real(0) && p.lag_start_m < Real(1) && p.lag_stop_m > p.lag_start_m &&
         p.lag_stop_m < Real(1) && p.stuck_speed_m_s >= Real(0) && p.stuck_speed_m_s < Real(10) &&
         p.max_lag_s >= Real(0) && p.max_lag_s < Real(10);
}

// The clock's rate for a lag (in the move's direction, m): 1 up to lag_start, 0 from lag_stop.
template <typename Real>
constexpr Real demand_warp_rate(const DemandWarpParams<Real>& p, Real lag_m) {
  if (!(lag_m > p.lag_start_m)) return Real(1);
  if (!(lag_m < p.lag_stop_m)) return Real(0);
  return Real(1) - (lag_m - p.lag_start_m) / (p.lag_stop_m - p.lag_start_m);
}

template <typename Real = float>
class DemandWarp {
 public:
  void reset() {
    count_ = 0;
    newest_ = 0;
    lag_ticks_ = 0;
    rate_ = Real(1);
  }

  // The input the law works on this tick: the demand replayed lag_ticks() behind, e from it.
  // v_m_s: the law's own speed estimate (the last tick's).
  ControlInput<Real> apply(const DemandWarpParams<Real>& p, const ControlInput<Real>& in,
                           Real v_m_s) {
    if (!p.enabled) {
      reset();
      return in;
    }
    record(in);
    // The clock advances by its rate per tick: what it falls behind adds to the lag.
    const Real record_lag = static_cast<Real>(count_ - 1);
    const Real asked_lag = in.dt_s > Real(0) ? p.max_lag_s / in.dt_s : Real(0);
    const Real max_lag = asked_lag < record_lag ? asked_lag : record_lag;
    lag_ticks_ = clamp(lag_ticks_ + (Real(1) - rate_), Real(0), max_lag);
    Sample r = at(lag_ticks_);
    // Caught up: the demand has rested over the whole lag, the replay is the demand.
    if (lag_ticks_ > Real(0) && r.v == Real(0) && r.a == Real(0) && r.y == in.y_d_m &&
        in.y_d_dot_m_s == Real(0) && in.y_d_ddot_m_s2 == Real(0)) {
      lag_ticks_ = 0;
      r = at(0);
    }
    // Next tick's rate from the lag now, in the direction the replay moves.
    const Real lag_m = sign(r.v) * (r.y - in.y_m);
    const bool stuck = std::fabs(v_m_s) <= p.stuck_speed_m_s;
    rate_ = stuck && lag_ticks_ < max_lag ? demand_warp_rate(p, lag_m) : Real(1);
    ControlInput<Real> out = in;
    out.y_d_m = r.y;
    out.y_d_dot_m_s = r.v * rate_;
    out.y_d_ddot_m_s2 = r.a * rate_ * rate_;
    out.e_m = out.y_d_m - in.y_m;
    out.e_dot_m_s = out.y_d_dot_m_s - in.v_m_s;
    out.e_ddot_m_s2 = out.y_d_ddot_m_s2 - in.a_m_s2;
    return out;
  }

  Real lag_ticks() const { return lag_ticks_; }
  Real rate() const { return rate_; }

 private:
  struct Sample {
    Real y = 0;
    Real v = 0;
    Real a = 0;
  };

  void record(const ControlInput<Real>& in) {
    newest_ = (newest_ + 1) % kDemandWarpRecordTicks;
    record_[newest_] = Sample{in.y_d_m, in.y_d_dot_m_s, in.y_d_ddot_m_s2};
    if (count_ < kDemandWarpRecordTicks) ++count_;
  }

  // The sample lag ticks before the newest, interpolated between the two around it.
  Sample at(Real lag) const {
    const int whole = static_cast<int>(lag);
    const Real frac = lag - static_cast<Real>(whole);
    const Sample& a = record_[index(whole)];
    if (frac <= Real(0) || whole + 1 >= count_) return a;
    const Sample& b = record_[index(whole + 1)];
    // Exact at rest: a replay between two equal samples is that sample (rest stays rest).
    auto mix = [frac](Real x0, Real x1) { return x0 == x1 ? x0 : x0 + (x1 - x0) * frac; };
    return Sample{mix(a.y, b.y), mix(a.v, b.v), mix(a.a, b.a)};
  }

  int index(int back) const {
    return (newest_ - back + kDemandWarpRecordTicks) % kDemandWarpRecordTicks;
  }

  Sample record_[kDemandWarpRecordTicks] = {};
  int count_ = 0;
  int newest_ = 0;
  Real lag_ticks_ = 0;
  Real rate_ = Real(1);
};

}  // namespace servopneu::fw::control
