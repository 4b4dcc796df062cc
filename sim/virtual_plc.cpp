#include "sim/virtual_plc.hpp"

#include <cmath>

namespace servopneu::sim {

namespace {

constexpr std::uint16_t kShutdown = 0x06;
constexpr std::uint16_t kSwitchOn = 0x07;
constexpr std::uint16_t kEnableOperation = 0x0F;
constexpr std::uint16_t kNewSetPoint = 1u << 4;
constexpr std::uint16_t kChangeSetImmediately = 1u << 5;
constexpr std::uint16_t kSetPointAcknowledge = 1u << 12;
constexpr std::uint16_t kOperationEnabledMask = 0x6F;
constexpr std::uint16_t kOperationEnabled = 0x27;

std::int32_t to_nm(double m) {
  return static_cast<std::int32_t>(std::llround(m * 1e9));
}

}  // namespace

VirtualPlc::VirtualPlc(const Scenario& scenario) {
  if (scenario.demand.kind == DemandKind::sequence) {
    set_points_ = scenario.demand.sequence_m;
  } else {
    set_points_.emplace_back(scenario.demand.at_s, scenario.demand.to_m);
  }
}

void VirtualPlc::before_tick(double t_s, std::uint16_t statusword, fw::unit::PlcObjects& plc) {
  // The enable sequence, stepped on the state the unit reports (CiA 402 decoding, docs/plc.md).
  if ((statusword & 0x4F) == 0x40) {  // switch on disabled
    plc.controlword = kShutdown;
    return;
  }
  if ((statusword & kOperationEnabledMask) == 0x21) {  // ready to switch on
    plc.controlword = kSwitchOn;
    return;
  }
  if ((statusword & kOperationEnabledMask) == 0x23) {  // switched on
    plc.controlword = kEnableOperation;
    return;
  }
  if ((statusword & kOperationEnabledMask) != kOperationEnabled) return;
  if (pulse_high_) {
    // Hold bit 4 until the unit acknowledges, then drop it (handshake step 4).
    if (statusword & kSetPointAcknowledge) {
      plc.controlword = kEnableOperation;
      pulse_high_ = false;
    }
    return;
  }
  if (next_ < set_points_.size() && t_s + 1e-12 >= set_points_[next_].first &&
      !(statusword & kSetPointAcknowledge)) {
    plc.target_position_nm = to_nm(set_points_[next_].second);
    plc.controlword = kEnableOperation | kNewSetPoint | kChangeSetImmediately;
    pulse_high_ = true;
    ++next_;
  }
}

double VirtualPlc::target_at(double t_s) const {
  double target = std::nan("");
  for (const auto& [t, x] : set_points_)
    if (t <= t_s) target = x;
  return target;
}

}  // namespace servopneu::sim
