#pragma once
// The address ranges of the object dictionary's blocks (docs/plc.md "Address blocks").
// Each block has room to grow; an object's address is its block's base plus its own
// offset, so adding an object never moves another. Holding 0-17, holding 100 and input
// 0-13 / 100-117 are the PLC interface's fixed addresses and never change.
#include <cstddef>
#include <cstdint>

namespace servopneu::fw::dictionary {

struct AddressBlock {
  const char* name;
  std::uint16_t first;
  std::uint16_t last;  // inclusive
};

namespace holding {
inline constexpr AddressBlock kPlcObjects{"plc", 0, 99};  // 0-17 in use, fixed
inline constexpr AddressBlock kParameterCommand{"parameter_command", 100, 109};
inline constexpr AddressBlock kUnit{"unit", 1000, 1199};
inline constexpr AddressBlock kEstimator{"estimator", 1200, 1299};
inline constexpr AddressBlock kMotion{"motion", 1300, 1399};
inline constexpr AddressBlock kDrivers{"drivers", 1400, 1499};
inline constexpr AddressBlock kLawSelector{"law", 1500, 1599};
inline constexpr AddressBlock kSmc{"smc", 1600, 1799};
inline constexpr AddressBlock kPid{"pid", 1800, 1899};
inline constexpr AddressBlock kNonlinearPid{"nonlinear_pid", 1900, 1999};
inline constexpr AddressBlock kPva{"pva", 2000, 2099};
inline constexpr AddressBlock kAdaptiveStr{"adaptive_str", 2100, 2199};
inline constexpr AddressBlock kFuzzyPd{"fuzzy_pd", 2200, 2399};
inline constexpr AddressBlock kNeuralRbf{"neural_rbf", 2400, 2499};
inline constexpr AddressBlock kProductSmc{"product_smc", 2500, 2999};
// Reserved for the objects the open work adds; listed so that nothing else takes them.
inline constexpr AddressBlock kCommissioning{"commissioning", 3000, 3499};
inline constexpr AddressBlock kHoming{"homing", 3500, 3599};
inline constexpr AddressBlock kForceMode{"force", 3600, 3699};
inline constexpr AddressBlock kRecords{"records", 4000, 5999};
}  // namespace holding

namespace input {
inline constexpr AddressBlock kPlcStatus{"plc_status", 0, 99};  // 0-13 in use, fixed
inline constexpr AddressBlock kHealth{"health", 100, 199};      // 100-117 in use, fixed
inline constexpr AddressBlock kSignals{"signals", 200, 399};
inline constexpr AddressBlock kFaultHistory{"fault_history", 400, 599};
inline constexpr AddressBlock kCommissioning{"commissioning", 600, 799};
}  // namespace input

constexpr bool contains(const AddressBlock& block, std::uint32_t address) {
  return address >= block.first && address <= block.last;
}

// Every block of a space in address order, for the consumers that group objects by block
// (`servopneu objects`, docs/plc.md, the page's editor).
inline constexpr const AddressBlock* kHoldingBlocks[] = {
    &holding::kPlcObjects,  &holding::kParameterCommand,
    &holding::kUnit,        &holding::kEstimator,
    &holding::kMotion,      &holding::kDrivers,
    &holding::kLawSelector, &holding::kSmc,
    &holding::kPid,         &holding::kNonlinearPid,
    &holding::kPva,         &holding::kAdaptiveStr,
    &holding::kFuzzyPd,     &holding::kNeuralRbf,
    &holding::kProductSmc,  &holding::kCommissioning,
    &holding::kHoming,      &holding::kForceMode,
    &holding::kRecords};
inline constexpr const AddressBlock* kInputBlocks[] = {&input::kPlcStatus, &input::kHealth,
                                                       &input::kSignals, &input::kFaultHistory,
                                                       &input::kCommissioning};

// The block holding `address` in `space`'s list, or nullptr for an address outside every block.
template <std::size_t N>
constexpr const AddressBlock* block_of(const AddressBlock* const (&blocks)[N],
                                       std::uint32_t address) {
  for (const AddressBlock* block : blocks)
    if (contains(*block, address)) return block;
  return nullptr;
}

// The blocks of a space do not overlap and are in address order.
template <std::size_t N>
constexpr bool blocks_ordered(const AddressBlock* const (&blocks)[N]) {
  for (std::size_t i = 0; i < N; ++i) {
    if (blocks[i]->first > blocks[i]->last) return false;
    if (i > 0 && blocks[i - 1]->last >= blocks[i]->first) return false;
  }
  return true;
}
static_assert(blocks_ordered(kHoldingBlocks));
static_assert(blocks_ordered(kInputBlocks));

}  // namespace servopneu::fw::dictionary
