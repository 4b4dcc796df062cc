#pragma once
// Input registers, walked from the objects that describe them: the PLC's status block
// (0-13), the unit's health block (100-117), the tick's signals (200-), the fault
// history (400-) and the commissioning report (600-), all read from the tick's snapshot,
// the unit's fault history and its commissioning report (docs/plc.md). The status and health
// objects that are snapshot signals (statusword, position, ...) are rows of kSignals
// (unit_snapshot.hpp); the rest are declared here.
#include <concepts>
#include <cstddef>
#include <cstdint>

#include "firmware/commissioning/commissioning_objects.hpp"
#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"
#include "firmware/unit/plc/object_codec.hpp"
#include "firmware/unit/plc/register_access.hpp"
#include "firmware/unit/supervision/fault_history.hpp"

namespace servopneu::fw::unit {

namespace detail {
constexpr std::uint16_t saturate_u16(double v) {
  if (!(v > 0.0)) return 0;
  return v >= 65535.0 ? 65535 : static_cast<std::uint16_t>(v);
}

constexpr dictionary::ObjectInfo input_object(const dictionary::AddressBlock& block,
                                              std::uint16_t offset, const char* name,
                                              dictionary::ObjectType type, const char* unit,
                                              double max, const char* doc) {
  return {dictionary::RegisterSpace::input,
          static_cast<std::uint16_t>(block.first + offset),
          name,
          type,
          unit,
          dictionary::Access::read_only,
          type == dictionary::ObjectType::i16 ? -32768.0 : 0.0,
          max,
          0,
          doc};
}
}  // namespace detail

// An input object that is no snapshot signal of its own: an encoding of one for the PLC
// (pressures in mbar), the PLC's mode, the tick timing, the parameter layout.
template <typename Real>
struct InputObjectRow {
  dictionary::ObjectInfo object;
  double (*get)(const UnitSnapshot<Real>&, const PlcObjects&);
};

template <typename Real = float>
inline constexpr InputObjectRow<Real> kInputObjects[] = {
    {detail::input_object(dictionary::input::kPlcStatus, 1, "mode_of_operation_display",
                          dictionary::ObjectType::i16, "", 32767,
                          "0x6061: the mode in effect (1 = Profile Position, -1 = commissioning)"),
     [](const UnitSnapshot<Real>&, const PlcObjects& p) { return double(p.mode_of_operation); }},
    {detail::input_object(dictionary::input::kPlcStatus, 9, "pressure_a_mbar",
                          dictionary::ObjectType::u16, "mbar", 65535,
                          "chamber A pressure (absolute), 0 without pressure sensors"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) {
       return s.has_pressures ? double(detail::saturate_u16(double(s.pa_meas_pa) / 100.0)) : 0.0;
     }},
    {detail::input_object(dictionary::input::kPlcStatus, 10, "pressure_b_mbar",
                          dictionary::ObjectType::u16, "mbar", 65535,
                          "chamber B pressure (absolute), 0 without pressure sensors"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) {
       return s.has_pressures ? double(detail::saturate_u16(double(s.pb_meas_pa) / 100.0)) : 0.0;
     }},
    {detail::input_object(dictionary::input::kHealth, 0, "last_period_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "time between the last two ticks' starts"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) {
       return double(s.timing.last_period_us);
     }},
    {detail::input_object(dictionary::input::kHealth, 2, "min_period_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "shortest tick period seen"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) { return double(s.timing.min_period_us); }},
    {detail::input_object(dictionary::input::kHealth, 4, "max_period_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "longest tick period seen"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) { return double(s.timing.max_period_us); }},
    {detail::input_object(dictionary::input::kHealth, 6, "max_abs_jitter_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "worst |period - cycle_time| seen"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) {
       return double(s.timing.max_abs_jitter_us);
     }},
    {detail::input_object(dictionary::input::kHealth, 8, "missed_deadlines",
                          dictionary::ObjectType::u32, "", 4294967295.0,
                          "periods longer than cycle_time + deadline_tolerance"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) {
       return double(s.timing.missed_deadlines);
     }},
    {detail::input_object(dictionary::input::kHealth, 10, "last_exec_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "the last tick's own execution time"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) { return double(s.timing.last_exec_us); }},
    {detail::input_object(dictionary::input::kHealth, 12, "max_exec_us",
                          dictionary::ObjectType::u32, "us", 4294967295.0,
                          "the longest tick execution time seen"),
     [](const UnitSnapshot<Real>& s, const PlcObjects&) { return double(s.timing.max_exec_us); }},
    {detail::input_object(dictionary::input::kHealth, 14, "parameter_layout_version",
                          dictionary::ObjectType::u16, "", 65535,
                          "layout version of the parameter blob and map"),
     [](const UnitSnapshot<Real>&, const PlcObjects&) { return double(kParameterLayoutVersion); }},
    {detail::input_object(dictionary::input::kHealth, 15, "parameter_count",
                          dictionary::ObjectType::u16, "", 65535, "number of parameter objects"),
     [](const UnitSnapshot<Real>&, const PlcObjects&) { return double(kParameterCount<Real>); }},
};

namespace detail {

// The input blocks the unit serves. Each is used without holes from its first address
// (a test checks it), so a read is mapped when it lies within one block's used range.
inline constexpr const dictionary::AddressBlock* kServedInputBlocks[] = {
    &dictionary::input::kPlcStatus, &dictionary::input::kHealth, &dictionary::input::kSignals,
    &dictionary::input::kFaultHistory, &dictionary::input::kCommissioning};

// Calls f(object) for every input object, with its value as a callable.
template <typename Real, typename F>
constexpr void for_each_input_object(F&& f) {
  for (const auto& row : kSignals<Real>) f(row.object);
  for (const auto& row : kInputObjects<Real>) f(row.object);
  for (std::size_t i = 0; i < kFaultHistoryObjectCount; ++i) f(fault_history_object(i));
  for (const auto& row : commissioning::kCommissioningObjects<Real>) f(row.object);
}

// One past the last register any object of `block` uses.
template <typename Real>
constexpr std::uint32_t used_end(const dictionary::AddressBlock& block) {
  std::uint32_t end = block.first;
  for_each_input_object<Real>([&](const dictionary::ObjectInfo& o) {
    const std::uint32_t last = std::uint32_t{o.address} + dictionary::register_count(o.type);
    if (dictionary::contains(block, o.address) && last > end) end = last;
  });
  return end;
}

inline constexpr std::size_t kInputImageMax = 128;

template <typename Real>
constexpr bool images_fit() {
  for (const dictionary::AddressBlock* block : kServedInputBlocks) {
    if (used_end<Real>(*block) - block->first > kInputImageMax) return false;
  }
  return true;
}

// The registers of `block` from its first address, at most kInputImageMax.
template <typename Real>
void encode_input_block(const dictionary::AddressBlock& block, const UnitSnapshot<Real>& s,
                        const PlcObjects& plc, const FaultHistory& faults,
                        const commissioning::CommissioningReport<Real>& report,
                        std::uint16_t* image) {
  const auto put = [&](const dictionary::ObjectInfo& o, double value) {
    if (dictionary::contains(block, o.address))
      put_object(o.type, value, image + o.address - block.first);
  };
  for (const auto& row : kSignals<Real>) put(row.object, row.get(s));
  for (const auto& row : kInputObjects<Real>) put(row.object, row.get(s, plc));
  if (&block == &dictionary::input::kFaultHistory) {
    for (std::size_t i = 0; i < kFaultHistoryObjectCount; ++i)
      put(fault_history_object(i), fault_history_value(faults, i));
  }
  if (&block == &dictionary::input::kCommissioning) {
    for (const auto& row : commissioning::kCommissioningObjects<Real>)
      put(row.object, row.get(report));
  }
}

}  // namespace detail

// What the input map needs besides the register map's unit interface: the fault history
// and the commissioning report.
template <typename U>
concept InputRegisterUnit = RegisterUnit<U> && requires(const U cu) {
  { cu.fault_history() } -> std::convertible_to<const FaultHistory&>;
  {
    cu.commissioning()
    } -> std::convertible_to<const commissioning::CommissioningReport<typename U::real_type>&>;
};

template <InputRegisterUnit Unit>
ModbusException read_input(Unit& unit, std::uint16_t addr, std::uint16_t count, std::uint16_t* out,
                           RequestOrigin origin = RequestOrigin::plc) {
  using Real = typename Unit::real_type;
  static constexpr std::uint32_t kUsedEnd[] = {
      detail::used_end<Real>(*detail::kServedInputBlocks[0]),
      detail::used_end<Real>(*detail::kServedInputBlocks[1]),
      detail::used_end<Real>(*detail::kServedInputBlocks[2]),
      detail::used_end<Real>(*detail::kServedInputBlocks[3]),
      detail::used_end<Real>(*detail::kServedInputBlocks[4])};
  static_assert(sizeof kUsedEnd / sizeof kUsedEnd[0] ==
                sizeof detail::kServedInputBlocks / sizeof detail::kServedInputBlocks[0]);
  static_assert(detail::images_fit<Real>(), "an input block outgrew kInputImageMax");
  if (count == 0 || count > regs::kMaxReadCount) return ModbusException::illegal_data_value;
  const std::uint32_t end = std::uint32_t{addr} + count;
  const dictionary::AddressBlock* block = nullptr;
  for (std::size_t b = 0; b < sizeof kUsedEnd / sizeof kUsedEnd[0]; ++b) {
    const dictionary::AddressBlock& candidate = *detail::kServedInputBlocks[b];
    if (addr >= candidate.first && end <= kUsedEnd[b]) block = &candidate;
  }
  if (block == nullptr) return ModbusException::illegal_data_address;
  std::uint16_t image[detail::kInputImageMax] = {};
  detail::encode_input_block<Real>(*block, unit.snapshot(), unit.plc(), unit.fault_history(),
                                   unit.commissioning(), image);
  for (std::uint32_t i = 0; i < count; ++i) out[i] = image[addr - block->first + i];
  if (feeds_watchdog(origin)) unit.note_valid_request();
  return ModbusException::none;
}

}  // namespace servopneu::fw::unit
