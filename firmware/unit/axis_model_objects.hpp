#pragma once
// The unit's axis model (holding 3000-, the commissioning block): what the unit knows of
// its cylinder, valve and air, one parameter set like every other (readable, writable
// outside Operation enabled, saved and restored with holding 100). The data sheet fills it
// (or the host's setup), the commissioning routine replaces what it measures (moving mass,
// valve overlap, friction, breakaway friction, valve conductance) and sets `identified`; the unit
// copies it into the product law's model whenever its parameters change (docs/commissioning.md).
// Each row's offset is permanent: append new rows at the end, never renumber. These rows
// were once the product law's model rows (holding 2500-2524 and 2570, which stay unused).
#include <cstdint>

#include "firmware/control/pneumatic_axis_model.hpp"
#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::unit {

template <typename Real = float>
struct AxisModelParams {
  control::PneumaticAxisModel<Real> model{};
  // 1 when the model came from a successful commissioning run, 0 from the data sheet or
  // a write; any write of the model keeps what the writer says.
  std::int32_t identified = 0;
};

template <typename Real>
constexpr bool valid(const AxisModelParams<Real>& p) {
  return control::valid(p.model);
}

template <typename Real>
inline constexpr dictionary::Row<AxisModelParams<Real>> kAxisModelRows[] = {
    SERVOPNEU_ROW(AxisModelParams<Real>, 0, "axis_model.bore", "m", f32, 0, 1, model.bore_m,
                  "axis model: piston bore"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 2, "axis_model.rod", "m, 0 = rodless", f32, 0, 1,
                  model.rod_m, "axis model: rod diameter"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 4, "axis_model.stroke", "m", f32, 0, 10, model.stroke_m,
                  "axis model: stroke"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 6, "axis_model.dead_volume_a", "m^3", f32, 0, 1,
                  model.dead_volume_a_m3, "axis model: dead volume of chamber A"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 8, "axis_model.dead_volume_b", "m^3", f32, 0, 1,
                  model.dead_volume_b_m3, "axis model: dead volume of chamber B"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 10, "axis_model.moving_mass", "kg, with the payload", f32,
                  0, 1e4, model.moving_mass_kg,
                  "axis model: moving mass (identified by commissioning)"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 12, "axis_model.supply", "Pa absolute", f32, 0, 5e6,
                  model.supply_pa,
                  "axis model: supply pressure; write it when the supply changes, the gains "
                  "follow without a new identification"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 14, "axis_model.atmosphere", "Pa", f32, 0, 2e5,
                  model.atmospheric_pa, "axis model: atmospheric pressure"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 16, "axis_model.valve_conductance", "m^3/(s Pa)", f32, 0,
                  1e-5, model.valve_conductance_m3_per_s_pa,
                  "axis model: sonic conductance of the valve at full spool (identified: the one "
                  "that gives the measured velocity gain)"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 18, "axis_model.valve_critical_ratio", "-", f32, 0, 1,
                  model.valve_critical_ratio, "axis model: critical pressure ratio of the valve"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 20, "axis_model.valve_overlap", "fraction of travel", f32,
                  0, 0.5, model.valve_overlap,
                  "axis model: spool overlap (identified by commissioning)"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 22, "axis_model.polytropic_index", "-", f32, 1, 1.4,
                  model.polytropic_index, "axis model: polytropic index of the air"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 24, "axis_model.temperature", "K", f32, 200, 400,
                  model.temperature_k, "axis model: air temperature"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 26, "axis_model.friction", "N", f32, 0, 1e5,
                  model.friction_n, "axis model: Coulomb friction (identified by commissioning)"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 28, "axis_model.identified", "0/1", i32, 0, 1, identified,
                  "1: the model came from a successful commissioning run"),
    SERVOPNEU_ROW(AxisModelParams<Real>, 30, "axis_model.static_friction", "N, 0 = unknown", f32, 0,
                  1e5, model.static_friction_n,
                  "axis model: breakaway (static) friction of the seals (identified by "
                  "commissioning)"),
};

}  // namespace servopneu::fw::unit
