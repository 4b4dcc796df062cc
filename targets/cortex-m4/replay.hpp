#pragma once
// The firmware tick the Cortex-M4 image runs, replayed on a recorded SSI frame sequence:
//   SSI reader -> estimator -> demand generator -> control law (LawBank) -> valve DAC code,
// once for every law of the bank.
// The image (main_cortex_m4.cpp, semihosting) and the host build (host_replay.cpp,
// stdout) include this same file and print the same text, one line per tick, floats as
// their IEEE bit patterns, so that compare_replay.py can diff them within a tolerance.
#include <bit>
#include <cstddef>
#include <cstdint>

#include "firmware/control/control_input.hpp"
#include "firmware/control/law_bank.hpp"
#include "firmware/drivers/ssi_reader.hpp"
#include "firmware/drivers/valve_dac.hpp"
#include "firmware/estimation/estimator.hpp"
#include "firmware/motion/demand_generator.hpp"
#include "targets/cortex-m4/replay_input.hpp"

namespace servopneu::replay {

namespace fw = servopneu::fw;

struct Row {
  std::uint32_t tick;
  fw::drivers::SsiStatus status;
  std::int32_t count;
  fw::estimation::Estimate<float> x;
  fw::motion::Demand<float> d;
  float u;
  std::uint16_t dac;
};

// What one tick runs; the replay uses the defaults, the benchmarks vary them.
struct TickConfig {
  fw::control::LawChoice law{};  // a sliding mode configuration or another law of the bank
  bool with_law = true;          // false: u = 0, to measure the tick around the law
  fw::estimation::EstimatorKind estimator = fw::estimation::EstimatorKind::kalman;
  fw::motion::DemandKind demand = fw::motion::DemandKind::scurve;
};

class ReplayUnit {
 public:
  static constexpr float kDt = static_cast<float>(kReplayDt_s);
  static constexpr float kUmToM = 1e-6f;

  explicit ReplayUnit(const TickConfig& cfg) : with_law_(cfg.with_law) {
    fw::estimation::EstimatorConfig<float> ec;
    ec.kind = cfg.estimator;
    ec.kalman.quantum_m = kUmToM;
    estimator_.configure(ec);
    demand_.configure({cfg.demand, {0.3f, 3.0f, 100.0f}, {0.005f, 2.0f}});
    fw::control::LawParams<float> params;
    params.smc_configuration = cfg.law.smc;
    params.smc = fw::control::smc_preset<float>(cfg.law.smc);
    laws_ = fw::control::LawBank<float>(params);
    laws_.select(cfg.law.kind);
  }

  Row step(std::uint32_t k, const SsiSample& sample) {
    const auto reading = ssi_.decode(sample.got, sample.raw);
    const float y_meas = static_cast<float>(reading.count) * kUmToM;
    if (k == 0) {
      estimator_.reset(y_meas);
      demand_.hold(y_meas);
    }
    // The PLC's set-points: a move, then a new target during it (change set immediately).
    if (k == 5) demand_.move_to(0.070f);
    if (k == 400) demand_.move_to(0.060f);
    const auto x = estimator_.update(y_meas, kDt);
    const auto d = demand_.update(kDt);
    fw::ControlInput<float> in;
    in.dt_s = kDt;
    in.y_d_m = d.y_m;
    in.y_d_dot_m_s = d.v_m_s;
    in.y_d_ddot_m_s2 = d.a_m_s2;
    in.y_m = x.y_m;
    in.v_m_s = x.v_m_s;
    in.a_m_s2 = x.a_m_s2;
    in.e_m = d.y_m - x.y_m;
    in.e_dot_m_s = d.v_m_s - x.v_m_s;
    in.e_ddot_m_s2 = d.a_m_s2 - x.a_m_s2;
    const float u = with_law_ ? laws_.update(in) : 0.0f;
    return {k, reading.status, reading.count, x, d, u, dac_.to_code(u)};
  }

 private:
  fw::drivers::SsiReader ssi_{};
  fw::estimation::Estimator<float> estimator_{};
  fw::motion::DemandGenerator<float> demand_{};
  fw::control::LawBank<float> laws_{};
  fw::drivers::ValveDac<float> dac_{};
  bool with_law_;
};

// "law<<16|tick status count y v a y_d v_d a_d u dac", in hex (floats as bit patterns).
inline constexpr int kLineChars = 11 * 9 + 2;

inline char* put_hex(char* p, std::uint32_t v) {
  for (int shift = 28; shift >= 0; shift -= 4) *p++ = "0123456789ABCDEF"[(v >> shift) & 0xFu];
  *p++ = ' ';
  return p;
}

inline void format(const Row& r, char (&line)[kLineChars]) {
  char* p = line;
  p = put_hex(p, r.tick);
  p = put_hex(p, static_cast<std::uint32_t>(r.status));
  p = put_hex(p, static_cast<std::uint32_t>(r.count));
  for (float f : {r.x.y_m, r.x.v_m_s, r.x.a_m_s2, r.d.y_m, r.d.v_m_s, r.d.a_m_s2, r.u})
    p = put_hex(p, std::bit_cast<std::uint32_t>(f));
  p = put_hex(p, r.dac);
  p[-1] = '\n';
  *p = '\0';
}

// Runs the whole sequence once per law choice (every sliding mode configuration, then
// the other laws), handing each formatted line to `sink(const char*)`.
template <typename Sink>
void run(Sink&& sink, std::uint32_t repeat = 1) {
  for (std::uint32_t rep = 0; rep < repeat; ++rep) {
    for (std::size_t law = 0; law < fw::control::kLawChoiceCount; ++law) {
      TickConfig cfg;
      cfg.law = fw::control::law_choice(law);
      ReplayUnit unit(cfg);
      char line[kLineChars];
      std::uint32_t k = 0;
      for (const SsiSample& s : kReplayInput) {
        Row row = unit.step(k++, s);
        row.tick |= static_cast<std::uint32_t>(law) << 16;
        format(row, line);
        sink(line);
      }
    }
  }
}

}  // namespace servopneu::replay
