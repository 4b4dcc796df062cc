#pragma once
// Every control law in fixed memory, one of them selected, dispatched with a switch.
// This is what the positioning unit uses: select a law, edit its parameters through
// params(), call update() once per tick. No heap, no virtuals.
// - select() always resets the newly selected law (no bumpless transfer: the unit
//   switches laws only at rest).
// - update() refuses to run a law whose parameters fail valid(): it returns 0 (the
//   closed centre) and params_ok() turns false, so that a bad edit cannot reach the
//   valve; non-finite inputs also give 0 without touching any state.
// - The sliding mode controller has one parameter set (LawParams::smc); selecting a
//   configuration (smc_presets.hpp) writes its preset there (the smc.configuration object).
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/control/adaptive_str.hpp"
#include "firmware/control/control_input.hpp"
#include "firmware/control/control_math.hpp"
#include "firmware/control/fuzzy_pd.hpp"
#include "firmware/control/nonlinear_pid.hpp"
#include "firmware/control/pid.hpp"
#include "firmware/control/product_smc.hpp"
#include "firmware/control/pva.hpp"
#include "firmware/control/rbf_compensator.hpp"
#include "firmware/control/sliding_mode.hpp"
#include "firmware/control/smc_presets.hpp"

namespace servopneu::fw::control {

// Which law runs. The sliding mode controller is one law whose configuration (a thesis
// figure, smc_presets.hpp) is a parameter of its own (LawParams::smc_configuration), so the
// law and the surface or reaching kind cannot contradict each other.
enum class LawKind : std::uint8_t {
  smc,
  pid,
  nonlinear_pid,
  pva,
  adaptive_str,
  fuzzy_pd,
  neural_rbf,
  product_smc,  // the product law (product_smc.hpp)
};
inline constexpr std::size_t kLawKindCount = 8;

constexpr const char* law_name(LawKind k) {
  switch (k) {
    case LawKind::smc:
      return "smc";
    case LawKind::pid:
      return "pid";
    case LawKind::nonlinear_pid:
      return "nonlinear_pid";
    case LawKind::pva:
      return "pva";
    case LawKind::adaptive_str:
      return "adaptive_str";
    case LawKind::fuzzy_pd:
      return "fuzzy_pd";
    case LawKind::neural_rbf:
      return "neural_rbf";
    case LawKind::product_smc:
      return "product_smc";
  }
  return "?";
}

// What a scenario or the page names a law by: a sliding mode configuration by its figure
// ("smc_fig9_10" = smc with that configuration and its preset), every other law by its name.
struct LawChoice {
  LawKind kind = LawKind::smc;
  SmcConfig smc = SmcConfig::fig17_18;  // meaningful for kind smc only
};
inline constexpr std::size_t kLawChoiceCount = kSmcConfigCount + kLawKindCount - 1;

// Choice i: the sliding mode configurations first (in SmcConfig order), then the other laws.
constexpr LawChoice law_choice(std::size_t i) {
  if (i < kSmcConfigCount) return {LawKind::smc, static_cast<SmcConfig>(i)};
  return {static_cast<LawKind>(i - kSmcConfigCount + 1), SmcConfig::fig17_18};
}

constexpr const char* choice_name(LawChoice c) {
  return c.kind == LawKind::smc ? smc_config_name(c.smc) : law_name(c.kind);
}

// Parses a choice_name(); false for an unknown name (for host-side configuration).
constexpr bool law_from_name(const char* name, LawChoice& out) {
  for (std::size_t i = 0; i < kLawChoiceCount; ++i) {
    const char* a = choice_name(law_choice(i));
    const char* b = name;
    while (*a != '\0' && *a == *b) {
      ++a;
      ++b;
    }
    if (*a == '\0' && *b == '\0') {
      out = law_choice(i);
      return true;
    }
  }
  return false;
}

template <typename Real = float>
struct LawParams {
  // The sliding mode configuration last selected, and the parameters (its preset, then
  // whatever was written after it).
  SmcConfig smc_configuration = SmcConfig::fig17_18;
  SlidingModeParams<Real> smc = smc_preset<Real>(SmcConfig::fig17_18);
  PidParams<Real> pid{};
  NonlinearPidParams<Real> nonlinear_pid{};
  PvaParams<Real> pva{};
  AdaptiveStrParams<Real> adaptive_str{};
  FuzzyPdParams<Real> fuzzy_pd{};
  RbfParams<Real> neural_rbf{};
  ProductSmcParams<Real> product_smc{};
};

template <typename Real>
constexpr bool valid(const LawParams<Real>& p, LawKind k) {
  switch (k) {
    case LawKind::pid:
      return valid(p.pid);
    case LawKind::nonlinear_pid:
      return valid(p.nonlinear_pid);
    case LawKind::pva:
      return valid(p.pva);
    case LawKind::adaptive_str:
      return valid(p.adaptive_str);
    case LawKind::fuzzy_pd:
      return valid(p.fuzzy_pd);
    case LawKind::neural_rbf:
      return valid(p.neural_rbf);
    case LawKind::product_smc:
      return valid(p.product_smc);
    case LawKind::smc:
      return static_cast<std::size_t>(p.smc_configuration) < kSmcConfigCount && valid(p.smc);
  }
  return false;
}

template <typename Real>
constexpr bool valid(const LawParams<Real>& p) {
  for (std::size_t i = 0; i < kLawKindCount; ++i)
    if (!valid(p, static_cast<LawKind>(i))) return false;
  return true;
}

template <typename Real = float>
class LawBank {
 public:
  LawBank() = default;
  explicit LawBank(const LawParams<Real>& p) : params_(p) {}

  void select(LawKind k) {
    kind_ = is_known(k) ? k : kind_;
    reset();
  }
  LawKind selected() const { return kind_; }

  // Resets the selected law only (the others are reset when they are selected).
  void reset() {
    switch (kind_) {
      case LawKind::pid:
        pid_.reset();
        break;
      case LawKind::nonlinear_pid:
        npid_.reset();
        break;
      case LawKind::pva:
        pva_.reset();
        break;
      case LawKind::adaptive_str:
        str_.reset();
        break;
      case LawKind::fuzzy_pd:
        fuzzy_.reset();
        break;
      case LawKind::neural_rbf:
        rbf_.reset();
        break;
      case LawKind::product_smc:
        product_.reset();
        break;
      case LawKind::smc:
        smc_.reset();
        break;
    }
    params_ok_ = true;
  }

  Real update(const ControlInput<Real>& in) {
    params_ok_ = valid(params_, kind_);
    if (!params_ok_ || !finite_input(in)) return Real(0);
    Real u = 0;
    switch (kind_) {
      case LawKind::pid:
        u = run(pid_, params_.pid, in);
        break;
      case LawKind::nonlinear_pid:
        u = run(npid_, params_.nonlinear_pid, in);
        break;
      case LawKind::pva:
        u = run(pva_, params_.pva, in);
        break;
      case LawKind::adaptive_str:
        u = run(str_, params_.adaptive_str, in);
        break;
      case LawKind::fuzzy_pd:
        u = run(fuzzy_, params_.fuzzy_pd, in);
        break;
      case LawKind::neural_rbf:
        u = run(rbf_, params_.neural_rbf, in);
        break;
      case LawKind::product_smc:
        u = run(product_, params_.product_smc, in);
        break;
      case LawKind::smc:
        u = run(smc_, params_.smc, in);
        break;
    }
    return valve_command(u);
  }

  LawParams<Real>& params() { return params_; }
  const LawParams<Real>& params() const { return params_; }
  bool params_ok() const { return params_ok_; }  // false: the last update was refused

  // The law instances, for their diagnostics (signals(), terms(), model(), weights()).
  const SlidingModeController<Real>& sliding_mode() const { return smc_; }
  const Pid<Real>& pid() const { return pid_; }
  const NonlinearPid<Real>& nonlinear_pid() const { return npid_; }
  const Pva<Real>& pva() const { return pva_; }
  const AdaptiveStr<Real>& adaptive_str() const { return str_; }
  const FuzzyPd<Real>& fuzzy_pd() const { return fuzzy_; }
  const RbfCompensator<Real>& neural_rbf() const { return rbf_; }
  const ProductSmc<Real>& product_smc() const { return product_; }

 private:
  static constexpr bool is_known(LawKind k) { return static_cast<std::size_t>(k) < kLawKindCount; }

  // The bank's parameters are the source of truth: copied into the law every tick, so
  // that an edit through params() takes effect at the next tick.
  template <typename Law, typename P>
  static Real run(Law& law, const P& p, const ControlInput<Real>& in) {
    law.params() = p;
    return law.update(in);
  }

  LawParams<Real> params_{};
  LawKind kind_ = LawKind::smc;
  bool params_ok_ = true;
  SlidingModeController<Real> smc_{};
  Pid<Real> pid_{};
  NonlinearPid<Real> npid_{};
  Pva<Real> pva_{};
  AdaptiveStr<Real> str_{};
  FuzzyPd<Real> fuzzy_{};
  RbfCompensator<Real> rbf_{};
  ProductSmc<Real> product_{};
};

static_assert(ControlLaw<LawBank<float>, float>);
static_assert(ControlLaw<SlidingModeController<float>, float>);
static_assert(ControlLaw<Pid<float>, float>);
static_assert(ControlLaw<NonlinearPid<float>, float>);
static_assert(ControlLaw<Pva<float>, float>);
static_assert(ControlLaw<AdaptiveStr<float>, float>);
static_assert(ControlLaw<FuzzyPd<float>, float>);
static_assert(ControlLaw<RbfCompensator<float>, float>);
static_assert(ControlLaw<ProductSmc<float>, float>);

}  // namespace servopneu::fw::control
