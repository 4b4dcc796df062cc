#include "sim/virtual_plc.hpp"

#include <cmath>

namespace servopneu::sim {

namespace {

std::int32_t to_nm(double m) {
  return static_cast<std::int32_t>(std::llround(m * 1e9));
}

}  // namespace

VirtualPlc::VirtualPlc(const Scenario& scenario)
    : commissioning_(scenario.controller.commission ? Commissioning::running : Commissioning::off) {
  if (scenario.demand.kind == DemandKind::sequence) {
    set_points_ = scenario.demand.sequence_m;
  } else {
    set_points_.emplace_back(scenario.demand.at_s, scenario.demand.to_m);
  }
}

void VirtualPlc::before_tick(double t_s, std::uint16_t statusword, fw::unit::PlcObjects& plc) {
  using fw::unit::MasterProgress;
  if (commissioning_ == Commissioning::running) {
    const MasterProgress progress = master_.commission(statusword, plc);
    if (progress == MasterProgress::busy) return;
    // The result: Profile Position from here (the unit holds the present position), the
    // scenario's set-point times from now. A failed run leaves the unit as it is (in Fault
    // for an installation fault): the set-points then find it not enabled.
    commissioning_ = progress == MasterProgress::done ? Commissioning::done : Commissioning::failed;
    plc.mode_of_operation = fw::unit::kModeProfilePosition;
    for (auto& set_point : set_points_) set_point.first += t_s;
    return;
  }
  if (commissioning_ == Commissioning::failed) return;
  // The enable sequence first, one transition per tick on the state the unit reports.
  if (master_.enable(statusword, plc) != MasterProgress::done) return;
  if (master_.awaiting_acknowledge()) {
    master_.move(statusword, issued_, plc);  // bit 4 drops once bit 12 answers
    return;
  }
  if (next_ < set_points_.size() && t_s + 1e-12 >= set_points_[next_].first) {
    fw::unit::MasterSetPoint set_point;
    set_point.target_position_nm = to_nm(set_points_[next_].second);
    master_.move(statusword, set_point, plc);
    // Issued now, or on a later tick once the last set-point's acknowledge has gone.
    if (master_.awaiting_acknowledge()) {
      issued_ = set_point;
      ++next_;
    }
  }
}

double VirtualPlc::target_at(double t_s) const {
  double target = std::nan("");
  for (const auto& [t, x] : set_points_)
    if (t <= t_s) target = x;
  return target;
}

}  // namespace servopneu::sim
