// The unit link's view of the commissioning routine: its report (input block
// commissioning) with the axis model it writes (the parameter objects of the holding
// commissioning block). docs/commissioning.md describes the routine,
// docs/operating-window.md the page; UnitLink::commission (unit_link.cpp) starts it.
#include <algorithm>
#include <string>
#include <vector>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/unit/plc/input_registers.hpp"
#include "io/web/unit_link.hpp"

namespace servopneu::io::web {
namespace {
constexpr std::uint16_t kMaxReadCount = 125;  // registers per Modbus read
}  // namespace

bool UnitLink::read_commissioning(CommissioningView& out, std::string* error) {
  const auto& block = fw::dictionary::input::kCommissioning;
  out.report.clear();
  fw::unit::detail::for_each_input_object<float>([&](const fw::dictionary::ObjectInfo& o) {
    if (fw::dictionary::contains(block, o.address)) out.report.emplace_back(o, 0.0);
  });
  if (!out.report.empty()) {
    const std::uint32_t end = fw::unit::detail::used_end<float>(block);
    std::vector<std::uint16_t> regs(end - block.first);
    for (std::uint32_t a = block.first; a < end; a += kMaxReadCount) {
      const auto n = static_cast<std::uint16_t>(std::min<std::uint32_t>(kMaxReadCount, end - a));
      if (!read_input(static_cast<std::uint16_t>(a), n, regs.data() + (a - block.first), error))
        return false;
    }
    for (auto& [o, value] : out.report)
      value = fw::unit::detail::get_object(o.type, regs.data() + (o.address - block.first));
  }
  std::vector<ParameterValue> all;
  if (!read_parameters(all, error)) return false;
  out.model.clear();
  for (const ParameterValue& p : all) {
    if (fw::dictionary::contains(fw::dictionary::holding::kCommissioning, p.address))
      out.model.push_back(p);
  }
  return true;
}

}  // namespace servopneu::io::web
