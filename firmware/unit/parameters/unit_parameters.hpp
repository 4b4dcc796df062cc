#pragma once
// Everything the PLC or the host may configure while the unit is not enabled, and its
// parameter objects: each struct's rows (declared beside the struct, e.g.
// firmware/estimation/estimator_objects.hpp) lifted to their block's base
// (firmware/dictionary/address_blocks.hpp) into one address-sorted table. The register
// map, the persistence blob, the scenario keys, the page and docs/plc.md walk it. An
// object's address is permanent: a new one is a row appended at the end of its block.
#include <cstdint>

#include "firmware/control/adaptive_str_objects.hpp"
#include "firmware/control/fuzzy_pd_objects.hpp"
#include "firmware/control/law_bank.hpp"
#include "firmware/control/nonlinear_pid_objects.hpp"
#include "firmware/control/pid_objects.hpp"
#include "firmware/control/product_smc_objects.hpp"
#include "firmware/control/pva_objects.hpp"
#include "firmware/control/rbf_objects.hpp"
#include "firmware/control/smc_objects.hpp"
#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/parameter_table.hpp"
#include "firmware/drivers/driver_objects.hpp"
#include "firmware/drivers/onoff_objects.hpp"
#include "firmware/estimation/estimator_objects.hpp"
#include "firmware/motion/demand_objects.hpp"
#include "firmware/unit/axis_model_objects.hpp"
#include "firmware/unit/force_objects.hpp"
#include "firmware/unit/homing_objects.hpp"
#include "firmware/unit/record_objects.hpp"
#include "firmware/unit/unit_config.hpp"
#include "firmware/unit/unit_config_objects.hpp"

namespace servopneu::fw::unit {

using dictionary::ParamDescriptor;
using dictionary::ParamType;
using dictionary::value_in_range;
using drivers::kValveNullMaxV;
using drivers::kValveNullMinV;

// The persisted blob's layout (parameter_blob.hpp, input 114). 3: address-keyed records
// (a blob of an older set loads with the defaults of the objects it lacks). 2 was a
// row-ordered image of holding 110 + 2k, refused with a message.
inline constexpr std::uint16_t kParameterLayoutVersion = 3;

template <typename Real = float>
struct UnitParameters {
  UnitConfig<Real> unit{};
  estimation::EstimatorConfig<Real> estimator{};
  // Kind, jerk bound and sine of the demand; v and a come per move from the PLC profile
  // objects (0 = unit.max_velocity / max_acceleration).
  motion::DemandConfig<Real> motion{};
  drivers::ValveDacConfig<Real> valve{};
  drivers::SsiConfig ssi{};
  // Which actuator the unit drives, and the on/off valves' modulator (drivers block 1440-).
  drivers::ActuatorConfig<Real> actuator{};
  // The control law: which one runs, and every law's parameters (LawBank). The default
  // is the unit's own law (docs/control.md "The product law"); the thesis's sliding mode
  // configurations are chosen by name (controller.law = "smc_fig9_10", ...).
  control::LawKind law_kind = control::LawKind::product_smc;
  control::LawParams<Real> law{};
  // The axis as the unit knows it (data sheet, then commissioning); the unit copies its
  // model into law.product_smc.model, which has no objects of its own.
  AxisModelParams<Real> axis_model{};
  // Homing (mode 6) and the position records (mode -2): persisted with the set, so the
  // homing offset and the record table survive a restart.
  HomingParams homing{};
  RecordTable records{};
  // Force mode (mode -3): set value, ramp, window, permitted stroke and the force loop.
  ForceParams force{};
};

// The law selector block (holding 1500-): which law runs.
template <typename Real>
inline constexpr dictionary::Row<UnitParameters<Real>> kLawSelectorRows[] = {
    SERVOPNEU_ROW(UnitParameters<Real>, 0, "law_kind",
                  "0 smc, 1 pid, 2 nonlinear_pid, 3 pva, 4 adaptive_str, 5 fuzzy_pd, "
                  "6 neural_rbf, 7 product_smc",
                  i32, 0, control::kLawKindCount - 1, law_kind,
                  "the control law the unit runs (smc: as smc.configuration)"),
};

namespace parts {
// Where each struct of rows sits in UnitParameters.
#define SERVOPNEU_PART(NAME, PATH)              \
  struct NAME {                                 \
    static auto& of(auto& p) { return p PATH; } \
  }
SERVOPNEU_PART(Self, );
SERVOPNEU_PART(Unit, .unit);
SERVOPNEU_PART(Estimator, .estimator);
SERVOPNEU_PART(Motion, .motion);
SERVOPNEU_PART(Valve, .valve);
SERVOPNEU_PART(Ssi, .ssi);
SERVOPNEU_PART(Actuator, .actuator);
SERVOPNEU_PART(Law, .law);
SERVOPNEU_PART(Pid, .law.pid);
SERVOPNEU_PART(NonlinearPid, .law.nonlinear_pid);
SERVOPNEU_PART(Pva, .law.pva);
SERVOPNEU_PART(AdaptiveStr, .law.adaptive_str);
SERVOPNEU_PART(FuzzyPd, .law.fuzzy_pd);
SERVOPNEU_PART(NeuralRbf, .law.neural_rbf);
SERVOPNEU_PART(ProductSmc, .law.product_smc);
SERVOPNEU_PART(AxisModel, .axis_model);
SERVOPNEU_PART(Homing, .homing);
SERVOPNEU_PART(Records, .records);
SERVOPNEU_PART(Force, .force);
#undef SERVOPNEU_PART
}  // namespace parts

template <typename Real>
inline constexpr auto kParameterTable = [] {
  using P = UnitParameters<Real>;
  namespace b = dictionary::holding;
  using dictionary::block_rows;
  return dictionary::concat(
      block_rows<P, parts::Unit, kUnitConfigRows<Real>>(b::kUnit),
      block_rows<P, parts::Estimator, estimation::kEstimatorRows<Real>>(b::kEstimator),
      block_rows<P, parts::Motion, motion::kDemandRows<Real>>(b::kMotion),
      block_rows<P, parts::Valve, drivers::kValveDacRows<Real>>(b::kDrivers),
      block_rows<P, parts::Ssi, drivers::kSsiRows>(b::kDrivers),
      block_rows<P, parts::Actuator, drivers::kActuatorRows<Real>>(b::kDrivers),
      block_rows<P, parts::Self, kLawSelectorRows<Real>>(b::kLawSelector),
      block_rows<P, parts::Law, control::kSmcRows<Real>>(b::kSmc),
      block_rows<P, parts::Pid, control::kPidRows<Real>>(b::kPid),
      block_rows<P, parts::NonlinearPid, control::kNonlinearPidRows<Real>>(b::kNonlinearPid),
      block_rows<P, parts::Pva, control::kPvaRows<Real>>(b::kPva),
      block_rows<P, parts::AdaptiveStr, control::kAdaptiveStrRows<Real>>(b::kAdaptiveStr),
      block_rows<P, parts::FuzzyPd, control::kFuzzyPdRows<Real>>(b::kFuzzyPd),
      block_rows<P, parts::NeuralRbf, control::kRbfRows<Real>>(b::kNeuralRbf),
      block_rows<P, parts::ProductSmc, control::kProductSmcRows<Real>>(b::kProductSmc),
      block_rows<P, parts::AxisModel, kAxisModelRows<Real>>(b::kCommissioning),
      block_rows<P, parts::Homing, kHomingRows>(b::kHoming),
      block_rows<P, parts::Force, kForceRows>(b::kForceMode),
      block_rows<P, parts::Records, kRecordRows>(b::kRecords));
}();

template <typename Real>
inline constexpr std::size_t kParameterCount = kParameterTable<Real>.size();

static_assert(dictionary::addresses_valid(kParameterTable<float>, dictionary::kHoldingBlocks),
              "parameter objects must be address-sorted, apart, and inside their blocks");

// The object whose first register is `address`, or nullptr.
template <typename Real = float>
constexpr const ParamDescriptor<UnitParameters<Real>>* parameter_at(std::uint32_t address) {
  const int k = dictionary::find_by_address(kParameterTable<Real>, address);
  return k >= 0 && kParameterTable<Real>[k].address == address ? &kParameterTable<Real>[k]
                                                               : nullptr;
}

// The object named `name`, or nullptr (for host-side configuration and tests).
template <typename Real = float>
constexpr const ParamDescriptor<UnitParameters<Real>>* parameter_named(const char* name) {
  for (const auto& d : kParameterTable<Real>) {
    const char* a = d.name;
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == '\0' && *b == '\0') return &d;
  }
  return nullptr;
}

// The parameters as the law bank sees them: the product law's model is the axis model.
template <typename Real>
control::LawParams<Real> law_with_axis_model(const UnitParameters<Real>& p) {
  control::LawParams<Real> law = p.law;
  law.product_smc.model = p.axis_model.model;
  return law;
}

// Range of every row plus the rules that span rows.
template <typename Real>
bool parameters_valid(const UnitParameters<Real>& p) {
  if (!dictionary::all_in_range(kParameterTable<Real>, p)) return false;
  const auto qs = p.unit.quick_stop_option;
  if (qs != QuickStopOption::ramp_then_switch_on_disabled &&
      qs != QuickStopOption::ramp_then_stay) {
    return false;
  }
  // The laws' own rules (firmware/control/), for every law, selected or not.
  return p.unit.soft_limit_min_nm < p.unit.soft_limit_max_nm && p.ssi.min_count < p.ssi.max_count &&
         valid(p.homing) && valid(p.records) && valid(p.force) &&
         control::valid(law_with_axis_model(p));
}

}  // namespace servopneu::fw::unit
