// Valve flow: ISO 6358 and the thesis's nozzle form (docs/twin.md, valve flow).
#include "plant/orifice_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plant/valve_sizes.hpp"

namespace servopneu::plant {
namespace {

constexpr double kSupplyPa = 6e5 + kAtmosphericPressurePa;

double hf_conductance() {
  ProportionalValveParams v;
  EXPECT_TRUE(select_proportional_valve_size("MPYE-5-1/8-HF", v));
  return v.sonic_conductance_max_m3_per_s_pa;
}

TEST(OrificeFlow, ChokedFlowOfTheEighthInchHfValveFromSixBarGauge) {
  // docs/twin.md sanity figure: about 0.0235 kg/s; must hold within 2 %.
  const OrificeFlow iso(OrificeFlowParams{});
  const double mdot = iso.mass_flow_kg_s(hf_conductance(), kSupplyPa, kAtmosphericPressurePa);
  EXPECT_NEAR(mdot, 0.0235, 0.02 * 0.0235);
}

TEST(OrificeFlow, NozzleFormAgreesWhenChokedAndUsesItsOwnCriticalRatio) {
  OrificeFlowParams np;
  np.model = FlowModel::nozzle;
  const OrificeFlow nozzle(np);
  const OrificeFlow iso(OrificeFlowParams{});
  const double c = hf_conductance();
  EXPECT_NEAR(nozzle.mass_flow_kg_s(c, kSupplyPa, 1e5), iso.mass_flow_kg_s(c, kSupplyPa, 1e5),
              1e-9);
  EXPECT_NEAR(nozzle_choked_flow_function(), 0.4842, 1e-4);
  // Still choked just below 0.528, subsonic just above (ISO's b = 0.25 is subsonic there).
  EXPECT_DOUBLE_EQ(nozzle.normalized_flow(0.52), 1.0);
  EXPECT_LT(nozzle.normalized_flow(0.60), 0.999);
  EXPECT_LT(iso.normalized_flow(0.52), 0.95);
  // Psi itself at r = 0.8 (hand value: sqrt(3.5*(0.8^1.4286 - 0.8^1.7143)) = 0.39645).
  EXPECT_NEAR(nozzle.normalized_flow(0.8) * nozzle_choked_flow_function(), 0.39645, 1e-5);
}

TEST(OrificeFlow, SubsonicIsoFormulaByHand) {
  const OrificeFlow iso(OrificeFlowParams{});
  const double r = 0.7;
  const double s = (r - 0.25) / 0.75;
  EXPECT_NEAR(iso.normalized_flow(r), std::sqrt(1 - s * s), 1e-12);
}

TEST(OrificeFlow, ReverseFlowHasTheOppositeSignAndSameMagnitude) {
  const OrificeFlow iso(OrificeFlowParams{});
  const double c = hf_conductance();
  const double forward = iso.mass_flow_kg_s(c, 5e5, 3e5);
  EXPECT_GT(forward, 0.0);
  EXPECT_DOUBLE_EQ(iso.mass_flow_kg_s(c, 3e5, 5e5), -forward);
  EXPECT_DOUBLE_EQ(iso.mass_flow_kg_s(c, 4e5, 4e5), 0.0);
}

TEST(OrificeFlow, LaminarBranchKeepsTheSlopeFiniteAndTheFlowContinuous) {
  for (const FlowModel model : {FlowModel::iso6358, FlowModel::nozzle}) {
    OrificeFlowParams p;
    p.model = model;
    const OrificeFlow f(p);
    const double rl = p.laminar_ratio;
    EXPECT_NEAR(f.normalized_flow(rl - 1e-12), f.normalized_flow(rl + 1e-12), 1e-9);
    EXPECT_DOUBLE_EQ(f.normalized_flow(1.0), 0.0);
    // The slope above r_l is the secant to zero: finite and the same everywhere.
    const double slope = f.normalized_flow_slope(0.9995);
    EXPECT_TRUE(std::isfinite(slope));
    EXPECT_NEAR(slope, -f.normalized_flow(rl) / (1.0 - rl), 1e-9);
    EXPECT_NEAR(f.normalized_flow(0.9995), -slope * 0.0005, 1e-12);
  }
}

TEST(OrificeFlow, AnalyticSlopesMatchDifferences) {
  for (const FlowModel model : {FlowModel::iso6358, FlowModel::nozzle}) {
    OrificeFlowParams p;
    p.model = model;
    const OrificeFlow f(p);
    const double c = 1e-8;
    for (const auto& [p1, p2] :
         {std::pair{7e5, 5e5}, std::pair{3e5, 6e5}, std::pair{7e5, 1e5}, std::pair{4e5, 3.999e5}}) {
      const auto w = f.mass_flow_with_slopes(c, p1, p2);
      const double dp = 1.0;
      EXPECT_NEAR(w.mdot_kg_s, f.mass_flow_kg_s(c, p1, p2), 1e-15);
      const double d1 =
          (f.mass_flow_kg_s(c, p1 + dp, p2) - f.mass_flow_kg_s(c, p1 - dp, p2)) / (2 * dp);
      const double d2 =
          (f.mass_flow_kg_s(c, p1, p2 + dp) - f.mass_flow_kg_s(c, p1, p2 - dp)) / (2 * dp);
      EXPECT_NEAR(w.d_dp1_kg_s_pa, d1, 1e-3 * std::abs(d1) + 1e-14) << p1 << " " << p2;
      EXPECT_NEAR(w.d_dp2_kg_s_pa, d2, 1e-3 * std::abs(d2) + 1e-14) << p1 << " " << p2;
    }
  }
}

TEST(ValveSizes, TableOfPlantReference) {
  ProportionalValveParams v;
  ASSERT_TRUE(select_proportional_valve_size("MPYE-5-M5", v));
  EXPECT_DOUBLE_EQ(v.sonic_conductance_max_m3_per_s_pa, 4.0e-9);
  ASSERT_TRUE(select_proportional_valve_size("MPYE-5-3/8", v));
  EXPECT_DOUBLE_EQ(v.sonic_conductance_max_m3_per_s_pa, 8.1e-8);
  EXPECT_EQ(v.size, "MPYE-5-3/8");
  EXPECT_FALSE(select_proportional_valve_size("MPYE-5-1/2", v));
  EXPECT_EQ(v.size, "MPYE-5-3/8");
  EXPECT_EQ(proportional_valve_sizes().size(), 5U);
  // Each C_max reproduces its standard nominal flow (6 -> 5 bar gauge) within 3 %.
  const OrificeFlow iso(OrificeFlowParams{});
  for (const auto& size : proportional_valve_sizes()) {
    const double mdot =
        iso.mass_flow_kg_s(size.sonic_conductance_max_m3_per_s_pa, 7.013e5, 6.013e5);
    const double normal_l_per_min = mdot / kIso6358ReferenceDensityKgPerM3 * 60e3;
    EXPECT_NEAR(normal_l_per_min, size.nominal_flow_l_per_min, 0.03 * size.nominal_flow_l_per_min)
        << size.name;
  }
}

}  // namespace
}  // namespace servopneu::plant
