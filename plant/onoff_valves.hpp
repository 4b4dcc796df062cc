#pragma once
// Four fast 2/2 solenoid valves (the thesis's Darlington-driven digital outputs):
// bit0 P->A, bit1 A->R, bit2 P->B, bit3 B->R. A command change reaches the valve after the
// switching delay, then the opening rises (first order or ramp). The opening is an analytic
// function of time, so integrators evaluate it exactly at any stage time.
#include <array>
#include <cstdint>

#include "plant/axis_params.hpp"
#include "plant/valve_paths.hpp"

namespace servopneu::plant {

class OnOffValves {
 public:
  static constexpr int kValves = 4;
  static constexpr int kQueue = 8;  // pending switchings per valve (delay / tick + margin)

  explicit OnOffValves(const OnOffValveParams& params);

  // All valves settled in the state of mask at time t_s.
  void reset(std::uint8_t mask, double t_s);
  // A new command at t_s; valves whose bit changed switch at t_s + delay.
  void command(std::uint8_t mask, double t_s);
  // Opening 0..1 of valve i at time t_s (t_s at or after the last forget_before()).
  double opening(int valve, double t_s) const;
  ValvePathConductances conductances(double t_s) const;
  // The earliest pending switching strictly after t_s, or +inf.
  double next_switch_after(double t_s) const;
  // Applies the switchings up to t_s so that the queues stay short.
  void forget_before(double t_s);

 private:
  struct Segment {
    double start_s = 0.0;
    double start_opening = 0.0;
    double target = 0.0;
  };
  struct Pending {
    double time_s = 0.0;
    double target = 0.0;
  };
  struct Valve {
    Segment segment;
    std::array<Pending, kQueue> pending{};
    int pending_count = 0;
    double commanded = 0.0;  // last commanded target (after any pending)
  };

  double evaluate(const Segment& segment, double t_s) const;

  double conductance_;
  double delay_s_;
  double rise_s_;
  double tau_s_;
  bool ramp_;
  std::array<Valve, kValves> valves_{};
};

}  // namespace servopneu::plant
