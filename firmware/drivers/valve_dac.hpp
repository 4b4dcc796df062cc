#pragma once
// Normalized valve command u in [-1, 1] <-> 16-bit DAC code of the proportional valve
// (AD420 class, 0-10 V): volts = code / 65535 * 10, closed centre at 5 V
// (docs/twin.md, proportional valve: u_n = (u_V - 5) / 5). Calibration per valve: the
// voltage at which the spool actually closes (null offset) and a gain on the span; the command is
// clamped to [-1, 1] first and the code to the DAC range after the offset.
#include <cmath>
#include <cstdint>

namespace servopneu::fw::drivers {

template <typename Real = float>
struct ValveDacConfig {
  Real null_v = Real(5);   // measured closed-centre voltage of this valve
  Real gain = Real(1);     // span scale: u = +-1 gives null_v +- 5 V * gain
  Real u_limit = Real(1);  // |u| clamp before scaling
};

template <typename Real = float>
class ValveDac {
 public:
  static constexpr Real kFullScaleV = Real(10);
  static constexpr Real kMaxCode = Real(65535);
  static constexpr Real kHalfSpanV = Real(5);

  explicit ValveDac(const ValveDacConfig<Real>& cfg = {}) : cfg_(cfg) {}
  void configure(const ValveDacConfig<Real>& cfg) { cfg_ = cfg; }
  const ValveDacConfig<Real>& config() const { return cfg_; }

  static constexpr Real code_to_volts(std::uint16_t code) {
    return static_cast<Real>(code) / kMaxCode * kFullScaleV;
  }

  static std::uint16_t volts_to_code(Real volts) {
    if (!(volts > Real(0))) return 0;  // also a NaN: 0 V
    const Real code = std::round(volts / kFullScaleV * kMaxCode);
    return code >= kMaxCode ? std::uint16_t{65535} : static_cast<std::uint16_t>(code);
  }

  // The code for command u; a NaN command gives the calibrated closed centre.
  std::uint16_t to_code(Real u) const {
    clamped_ = false;
    if (!std::isfinite(u)) {
      clamped_ = true;
      u = 0;
    }
    const Real lim = cfg_.u_limit;
    if (u > lim || u < -lim) {
      u = u > lim ? lim : -lim;
      clamped_ = true;
    }
    const Real volts = cfg_.null_v + u * kHalfSpanV * cfg_.gain;
    if (volts < Real(0) || volts > kFullScaleV) clamped_ = true;
    return volts_to_code(volts);
  }

  // The command a code stands for under this calibration (read-back, telemetry).
  Real to_u(std::uint16_t code) const {
    const Real span = kHalfSpanV * cfg_.gain;
    return span != Real(0) ? (code_to_volts(code) - cfg_.null_v) / span : Real(0);
  }

  // Whether the last to_code() had to clamp (command or DAC range).
  bool clamped() const { return clamped_; }

 private:
  ValveDacConfig<Real> cfg_;
  mutable bool clamped_ = false;
};

}  // namespace servopneu::fw::drivers
