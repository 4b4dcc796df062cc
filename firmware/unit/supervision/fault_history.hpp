#pragma once
// The unit's fault history: the last kCapacity latched faults (code, the tick they were
// latched in, the time since power-up), newest first, and how many were ever latched, so
// that a PLC or the page sees what happened before the fault it is looking at. A fault
// reset clears the error code (input 8) but never this history. Fixed size, no heap; in
// RAM only, so it starts empty at power-up (input fault_history block, docs/plc.md).
#include <cstddef>
#include <cstdint>

#include "firmware/dictionary/address_blocks.hpp"
#include "firmware/dictionary/object.hpp"
#include "firmware/unit/supervision/error_code.hpp"

namespace servopneu::fw::unit {

struct FaultRecord {
  ErrorCode code = ErrorCode::none;
  std::uint32_t cycle = 0;    // the tick counter (input 12-13) when it was latched
  std::uint32_t time_ms = 0;  // since power-up (wraps after 49 days)
};

class FaultHistory {
 public:
  static constexpr std::size_t kCapacity = 16;

  void record(ErrorCode code, std::uint32_t cycle, std::uint32_t time_ms) {
    ring_[next_] = {code, cycle, time_ms};
    next_ = (next_ + 1) % kCapacity;
    if (count_ != 0xFFFFFFFFu) ++count_;
  }

  // Faults ever recorded (saturates at 2^32 - 1); more than kCapacity means some were
  // overwritten.
  std::uint32_t count() const { return count_; }
  std::size_t size() const { return count_ < kCapacity ? count_ : kCapacity; }

  // k = 0 is the newest; an entry beyond size() reads as an empty record.
  FaultRecord newest(std::size_t k) const {
    if (k >= size()) return {};
    return ring_[(next_ + kCapacity - 1 - k) % kCapacity];
  }

 private:
  FaultRecord ring_[kCapacity]{};
  std::size_t next_ = 0;
  std::uint32_t count_ = 0;
};

// ---- the history as objects of the input block fault_history ------------------------------
// fault_count (u32) at the block's base, then kCapacity entries of kFaultEntryRegisters
// registers, newest first: entry k's code (u16), cycle (u32) and time_ms (u32). An entry
// not yet filled reads 0.
inline constexpr std::uint16_t kFaultEntriesOffset = 2;
inline constexpr std::uint16_t kFaultEntryRegisters = 5;

namespace detail {
struct FaultField {
  const char* name;
  dictionary::ObjectType type;
  std::uint16_t offset;  // within the entry
  const char* unit;
  const char* doc;
  double (*get)(const FaultRecord&);
};

inline constexpr FaultField kFaultFields[] = {
    {"code", dictionary::ObjectType::u16, 0, "", "error code (0x603F) of the entry (0 newest)",
     [](const FaultRecord& r) { return double(static_cast<std::uint16_t>(r.code)); }},
    {"cycle", dictionary::ObjectType::u32, 1, "ticks", "tick counter when it was latched",
     [](const FaultRecord& r) { return double(r.cycle); }},
    {"time_ms", dictionary::ObjectType::u32, 3, "ms", "time since power-up when it was latched",
     [](const FaultRecord& r) { return double(r.time_ms); }},
};
inline constexpr std::size_t kFaultFieldCount = sizeof kFaultFields / sizeof kFaultFields[0];

// "fault.<k>.<field>", built at compile time so that every entry has a name of its own.
struct FaultObjectName {
  char text[24];
};
struct FaultObjectNames {
  FaultObjectName entry[FaultHistory::kCapacity * kFaultFieldCount];
};
constexpr FaultObjectNames make_fault_object_names() {
  FaultObjectNames names{};
  for (std::size_t k = 0; k < FaultHistory::kCapacity; ++k) {
    for (std::size_t f = 0; f < kFaultFieldCount; ++f) {
      char* out = names.entry[k * kFaultFieldCount + f].text;
      std::size_t i = 0;
      for (const char* c = "fault."; *c != 0; ++c) out[i++] = *c;
      if (k >= 10) out[i++] = static_cast<char>('0' + k / 10);
      out[i++] = static_cast<char>('0' + k % 10);
      out[i++] = '.';
      for (const char* c = kFaultFields[f].name; *c != 0; ++c) out[i++] = *c;
    }
  }
  return names;
}
inline constexpr FaultObjectNames kFaultObjectNames = make_fault_object_names();
}  // namespace detail

// Object i of the block: 0 is fault_count, then entry k's field f at 1 + k * 3 + f.
inline constexpr std::size_t kFaultHistoryObjectCount =
    1 + FaultHistory::kCapacity * detail::kFaultFieldCount;

constexpr dictionary::ObjectInfo fault_history_object(std::size_t i) {
  using dictionary::ObjectType;
  const std::uint16_t base = dictionary::input::kFaultHistory.first;
  if (i == 0) {
    return {dictionary::RegisterSpace::input,
            base,
            "fault_count",
            ObjectType::u32,
            "",
            dictionary::Access::read_only,
            0,
            4294967295.0,
            0,
            "faults latched since power-up; more than 16 means the oldest were overwritten"};
  }
  const std::size_t k = (i - 1) / detail::kFaultFieldCount;
  const detail::FaultField& f = detail::kFaultFields[(i - 1) % detail::kFaultFieldCount];
  return {
      dictionary::RegisterSpace::input,
      static_cast<std::uint16_t>(base + kFaultEntriesOffset + k * kFaultEntryRegisters + f.offset),
      detail::kFaultObjectNames.entry[i - 1].text,
      f.type,
      f.unit,
      dictionary::Access::read_only,
      0,
      f.type == ObjectType::u16 ? 65535.0 : 4294967295.0,
      0,
      f.doc};
}

inline double fault_history_value(const FaultHistory& h, std::size_t i) {
  if (i == 0) return double(h.count());
  const std::size_t k = (i - 1) / detail::kFaultFieldCount;
  return detail::kFaultFields[(i - 1) % detail::kFaultFieldCount].get(h.newest(k));
}

}  // namespace servopneu::fw::unit
