#include "plant/onoff_valves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace servopneu::plant {

OnOffValves::OnOffValves(const OnOffValveParams& params)
    : conductance_(params.sonic_conductance_m3_per_s_pa),
      delay_s_(std::max(params.switching_delay_s, 0.0)),
      rise_s_(std::max(params.rise_time_s, 1e-6)),
      // A first-order rise from 10 % to 90 % takes tau*ln(9).
      tau_s_(std::max(params.rise_time_s, 1e-6) / std::log(9.0)),
      ramp_(params.ramp_rise) {}

void OnOffValves::reset(std::uint8_t mask, double t_s) {
  for (int i = 0; i < kValves; ++i) {
    const double target = (mask >> i) & 1U ? 1.0 : 0.0;
    valves_[i] = Valve{};
    valves_[i].segment = Segment{t_s, target, target};
    valves_[i].commanded = target;
  }
}

void OnOffValves::command(std::uint8_t mask, double t_s) {
  for (int i = 0; i < kValves; ++i) {
    Valve& valve = valves_[i];
    const double target = (mask >> i) & 1U ? 1.0 : 0.0;
    if (target == valve.commanded) continue;
    valve.commanded = target;
    if (valve.pending_count == kQueue) {
      // Faster toggling than the queue holds: the newest command wins the last slot.
      valve.pending[kQueue - 1].target = target;
      continue;
    }
    valve.pending[valve.pending_count++] = Pending{t_s + delay_s_, target};
  }
}

double OnOffValves::evaluate(const Segment& segment, double t_s) const {
  // A valve at rest where it was commanded (always so on an axis with a proportional valve):
  // both forms below come to the target exactly, without an exp per valve and tick.
  if (segment.start_opening == segment.target) return segment.target;
  const double elapsed_s = std::max(t_s - segment.start_s, 0.0);
  if (ramp_) {
    const double step = elapsed_s / rise_s_;
    return segment.target > segment.start_opening
               ? std::min(segment.start_opening + step, segment.target)
               : std::max(segment.start_opening - step, segment.target);
  }
  return segment.target + (segment.start_opening - segment.target) * std::exp(-elapsed_s / tau_s_);
}

double OnOffValves::opening(int i, double t_s) const {
  const Valve& valve = valves_[i];
  Segment segment = valve.segment;
  for (int k = 0; k < valve.pending_count && valve.pending[k].time_s <= t_s; ++k) {
    const double at_switch = evaluate(segment, valve.pending[k].time_s);
    segment = Segment{valve.pending[k].time_s, at_switch, valve.pending[k].target};
  }
  return evaluate(segment, t_s);
}

ValvePathConductances OnOffValves::conductances(double t_s) const {
  return ValvePathConductances{conductance_ * opening(0, t_s), conductance_ * opening(1, t_s),
                               conductance_ * opening(2, t_s), conductance_ * opening(3, t_s)};
}

double OnOffValves::next_switch_after(double t_s) const {
  double next = std::numeric_limits<double>::infinity();
  for (const Valve& valve : valves_) {
    for (int k = 0; k < valve.pending_count; ++k) {
      if (valve.pending[k].time_s > t_s) next = std::min(next, valve.pending[k].time_s);
    }
  }
  return next;
}

void OnOffValves::forget_before(double t_s) {
  for (Valve& valve : valves_) {
    int applied = 0;
    while (applied < valve.pending_count && valve.pending[applied].time_s <= t_s) {
      const Pending& p = valve.pending[applied];
      valve.segment = Segment{p.time_s, evaluate(valve.segment, p.time_s), p.target};
      ++applied;
    }
    std::copy(valve.pending.begin() + applied, valve.pending.begin() + valve.pending_count,
              valve.pending.begin());
    valve.pending_count -= applied;
  }
}

}  // namespace servopneu::plant
