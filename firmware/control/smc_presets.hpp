#pragma once
// Named configurations of the sliding mode controller: classical SMC and the
// combinations of the thesis's figures 6-18 (docs/control.md, "Sliding mode family",
// the preset table). Numbers are the dsnu25 starting points of docs/control.md; the
// presets differ only in which parts are switched on.
#include <cstddef>
#include <cstdint>

#include "firmware/control/sliding_mode.hpp"

namespace servopneu::fw::control {

enum class SmcConfig : std::uint8_t {
  classical,  // one line, switching
  fig6_7,     // two lines, switching
  fig9_10,    // two lines, modified boundary layer, accel. correction, PNM
  fig11,      // one line, boundary layer
  fig12,      // one line, modified boundary layer
  fig13,      // one line, double modified boundary layer
  fig14_15,   // two lines, double modified boundary layer, accel. correction (vertical)
  fig17_18,   // two lines, double modified boundary layer, accel. correction
};
inline constexpr std::size_t kSmcConfigCount = 8;

template <typename Real = float>
constexpr SlidingModeParams<Real> smc_preset(SmcConfig c) {
  SlidingModeParams<Real> p{};
  const auto set = [&p](SurfaceKind s, ReachingKind r, bool accel, bool pulse) {
    p.surface.kind = s;
    p.reaching.kind = r;
    p.accel.enabled = accel;
    p.pulse.enabled = pulse;
  };
  using S = SurfaceKind;
  using R = ReachingKind;
  switch (c) {
    case SmcConfig::classical:
      set(S::one_line, R::switching, false, false);
      break;
    case SmcConfig::fig6_7:
      set(S::two_lines, R::switching, false, false);
      break;
    case SmcConfig::fig9_10:
      set(S::two_lines, R::modified_boundary_layer, true, true);
      break;
    case SmcConfig::fig11:
      set(S::one_line, R::boundary_layer, false, false);
      break;
    case SmcConfig::fig12:
      set(S::one_line, R::modified_boundary_layer, false, false);
      break;
    case SmcConfig::fig13:
      set(S::one_line, R::double_modified_boundary_layer, false, false);
      break;
    case SmcConfig::fig14_15:
    case SmcConfig::fig17_18:
      set(S::two_lines, R::double_modified_boundary_layer, true, false);
      break;
  }
  return p;
}

constexpr const char* smc_config_name(SmcConfig c) {
  switch (c) {
    case SmcConfig::classical:
      return "smc_classical";
    case SmcConfig::fig6_7:
      return "smc_fig6_7";
    case SmcConfig::fig9_10:
      return "smc_fig9_10";
    case SmcConfig::fig11:
      return "smc_fig11";
    case SmcConfig::fig12:
      return "smc_fig12";
    case SmcConfig::fig13:
      return "smc_fig13";
    case SmcConfig::fig14_15:
      return "smc_fig14_15";
    case SmcConfig::fig17_18:
      return "smc_fig17_18";
  }
  return "?";
}

}  // namespace servopneu::fw::control
