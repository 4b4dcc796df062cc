// The reference axes (docs/twin.md, "Reference axes").
#include "plant/axis_params.hpp"

namespace servopneu::plant {

namespace {

AxisParams dsnu25() {
  AxisParams p;  // the defaults are the dsnu25 lab axis
  p.preset = "dsnu25";
  return p;
}

AxisParams dnc32() {
  AxisParams p;
  p.preset = "dnc32";
  p.cylinder.bore_m = 0.032;
  p.cylinder.rod_m = 0.012;
  p.cylinder.stroke_m = 0.320;
  p.cylinder.dead_volume_a_m3 = 12e-6;
  p.cylinder.dead_volume_b_m3 = 12e-6;
  p.cylinder.moving_mass_kg = 0.35;
  return p;
}

AxisParams dgpl25() {
  AxisParams p;
  p.preset = "dgpl25";
  p.cylinder.kind = CylinderKind::rodless;
  p.cylinder.bore_m = 0.025;
  p.cylinder.rod_m = 0.0;
  p.cylinder.stroke_m = 0.450;
  p.cylinder.dead_volume_a_m3 = 15e-6;
  p.cylinder.dead_volume_b_m3 = 15e-6;
  p.cylinder.moving_mass_kg = 0.6;
  // Rodless cylinders: friction about 2x the standard-seal figures (docs/twin.md).
  p.friction.static_n *= 2.0;
  p.friction.coulomb_n *= 2.0;
  p.friction.viscous_n_s_per_m *= 2.0;
  return p;
}

}  // namespace

bool axis_preset(const std::string& name, AxisParams& out) {
  if (name == "dsnu25") {
    out = dsnu25();
  } else if (name == "dnc32") {
    out = dnc32();
  } else if (name == "dgpl25") {
    out = dgpl25();
  } else {
    return false;
  }
  return true;
}

std::vector<std::string> axis_preset_names() {
  return {"dsnu25", "dnc32", "dgpl25"};
}

}  // namespace servopneu::plant
