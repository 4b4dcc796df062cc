#pragma once
// The PLC side of a closed-loop experiment: the CiA 402 enable sequence, then each
// set-point of the scenario with the handshake of docs/plc.md (bit 4 rising edge,
// "change set immediately", bit 4 cleared once acknowledged), both stepped by the CiA 402
// master the operating window uses as well (firmware/unit/plc/cia402_master.hpp). With
// controller.commission the master's commission command runs first (mode -1 until the
// routine's result), and the set-points follow in Profile Position, their times counted
// from the routine's end.
#include <cstdint>
#include <utility>
#include <vector>

#include "firmware/unit/plc/cia402_master.hpp"
#include "firmware/unit/plc/plc_objects.hpp"
#include "sim/scenario.hpp"

namespace servopneu::sim {

class VirtualPlc {
 public:
  explicit VirtualPlc(const Scenario& scenario);

  // Called before every unit tick with the unit's statusword of the last tick.
  void before_tick(double t_s, std::uint16_t statusword, fw::unit::PlcObjects& plc);

  // The set-point in force at t_s (the demand the metrics measure against).
  double target_at(double t_s) const;
  // The set-points as issued: with commissioning first, shifted to its end.
  const std::vector<std::pair<double, double>>& set_points() const { return set_points_; }
  // Whether the commissioning ran and ended done (false when not asked for).
  bool commissioned() const { return commissioning_ == Commissioning::done; }

 private:
  std::vector<std::pair<double, double>> set_points_;  // [t_s, position_m]
  std::size_t next_ = 0;
  fw::unit::Cia402Master master_;
  fw::unit::MasterSetPoint issued_;  // the set-point whose acknowledge is awaited
  enum class Commissioning : std::uint8_t { off, running, done, failed };
  Commissioning commissioning_ = Commissioning::off;
};

}  // namespace servopneu::sim
