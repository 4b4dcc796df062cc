#pragma once
// What the benchmarks time, the same code on the host (bench/firmware_tick_bench.cpp,
// ns per tick) and on the Cortex-M4 under qemu (measure-cortex-m4.sh, instructions per
// tick): each workload runs the 1000 ticks of the recorded SSI sequence.
//   empty        reads the input only: the loop overhead, the baseline of the ratios
//   ssi          SSI frame checks and Gray decoding
//   est_<kind>   SSI + one estimator
//   demand_<k>   one demand generator (with the replay's two set-points)
//   tick_no_law  SSI + estimator + demand + DAC, u = 0
//   tick_<law>   the full tick with one law choice (each smc configuration, each other law)
#include <cstddef>
#include <cstdint>

#include "targets/cortex-m4/replay.hpp"

namespace servopneu::replay {

inline constexpr std::size_t kEstimatorWorkloads = 4;
inline constexpr std::size_t kDemandWorkloads = 3;  // trapezoid, scurve, sine
inline constexpr std::size_t kFirstEstimator = 2;
inline constexpr std::size_t kFirstDemand = kFirstEstimator + kEstimatorWorkloads;
inline constexpr std::size_t kTickNoLaw = kFirstDemand + kDemandWorkloads;
inline constexpr std::size_t kFirstLaw = kTickNoLaw + 1;
inline constexpr std::size_t kWorkloadCount = kFirstLaw + fw::control::kLawChoiceCount;
inline constexpr std::size_t kTicksPerWorkload = sizeof(kReplayInput) / sizeof(kReplayInput[0]);

// Writes the workload's name into out (no allocation; at most 31 characters).
inline void workload_name(std::size_t w, char (&out)[32]) {
  const char* prefix = "";
  const char* name = "?";
  if (w == 0) {
    name = "empty";
  } else if (w == 1) {
    name = "ssi";
  } else if (w < kFirstDemand) {
    prefix = "est_";
    name = fw::estimation::name(fw::estimation::kEstimatorKinds[w - kFirstEstimator]);
  } else if (w < kTickNoLaw) {
    prefix = "demand_";
    name = fw::motion::name(fw::motion::kDemandKinds[w - kFirstDemand + 1]);
  } else if (w == kTickNoLaw) {
    name = "tick_no_law";
  } else if (w < kWorkloadCount) {
    prefix = "tick_";
    name = fw::control::choice_name(fw::control::law_choice(w - kFirstLaw));
  }
  std::size_t i = 0;
  for (const char* p = prefix; *p != '\0' && i < 31; ++p) out[i++] = *p;
  for (const char* p = name; *p != '\0' && i < 31; ++p) out[i++] = *p;
  out[i] = '\0';
}

// Runs one workload over the whole sequence; `sink(float)` consumes every result so
// that nothing is optimized away.
template <typename Sink>
void run_workload(std::size_t w, Sink&& sink) {
  constexpr float dt = ReplayUnit::kDt;
  if (w == 0) {
    for (const SsiSample& s : kReplayInput) sink(static_cast<float>(s.raw));
  } else if (w < kFirstDemand) {
    fw::drivers::SsiReader ssi;
    fw::estimation::EstimatorConfig<float> ec;
    if (w >= kFirstEstimator) ec.kind = fw::estimation::kEstimatorKinds[w - kFirstEstimator];
    ec.kalman.quantum_m = ReplayUnit::kUmToM;
    fw::estimation::Estimator<float> est(ec);
    bool first = true;
    for (const SsiSample& s : kReplayInput) {
      const float y = static_cast<float>(ssi.decode(s.got, s.raw).count) * ReplayUnit::kUmToM;
      if (w == 1) {
        sink(y);
        continue;
      }
      if (first) est.reset(y);
      first = false;
      sink(est.update(y, dt).a_m_s2);
    }
  } else if (w < kTickNoLaw) {
    fw::motion::DemandGenerator<float> gen(
        {fw::motion::kDemandKinds[w - kFirstDemand + 1], {0.3f, 3.0f, 100.0f}, {0.005f, 2.0f}});
    gen.hold(0.05f);
    std::uint32_t k = 0;
    for (const SsiSample& s : kReplayInput) {
      if (k == 5) gen.move_to(0.070f);
      if (k == 400) gen.move_to(0.060f);
      ++k;
      sink(gen.update(dt).a_m_s2 + static_cast<float>(s.got));
    }
  } else if (w < kWorkloadCount) {
    TickConfig cfg;
    cfg.with_law = w != kTickNoLaw;
    if (cfg.with_law) cfg.law = fw::control::law_choice(w - kFirstLaw);
    ReplayUnit unit(cfg);
    std::uint32_t k = 0;
    for (const SsiSample& s : kReplayInput) sink(static_cast<float>(unit.step(k++, s).dac));
  }
}

}  // namespace servopneu::replay
