#pragma once
// The position records (docs/plc.md "Position records"): a table of kRecordCount records
// in the records block (holding 4000-), record n (1-64) at 4000 + 24 (n - 1), eleven
// objects each, saved and restored with the parameter set (holding 100) and written outside
// Operation enabled like every parameter. The record-select mode (mode of operation -2,
// firmware/unit/records.hpp) runs them, started by a record number from the PLC.
// Field offsets inside a record are permanent; a new field takes one of the two spare
// objects at the end of each record's 24 registers.
#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>

#include "firmware/dictionary/parameter_table.hpp"

namespace servopneu::fw::unit {

inline constexpr std::size_t kRecordCount = 64;
inline constexpr std::uint16_t kRecordStride = 24;  // registers per record

// When a record hands over to its next one (after its dwell).
enum class RecordCondition : std::int32_t {
  motion_complete = 0,  // target reached (statusword bit 10's window and time)
  after_time = 1,       // condition_value ms after the record started
  at_position = 2,      // the position has passed condition_value nm towards the target
};
// A force record approaches its target, then presses with its force (mode -3's press,
// firmware/unit/force_mode.hpp, with the force block's ramp, window and stroke).
enum class RecordMode : std::int32_t { position = 0, force = 1 };

struct PositionRecord {
  std::int32_t target_nm = 0;
  std::int32_t relative = 0;            // 1: to the preceding target (as Profile Position, bit 6)
  std::int32_t velocity_um_s = 0;       // 0 = the unit's max_velocity
  std::int32_t acceleration_um_s2 = 0;  // 0 = the unit's max_acceleration
  std::int32_t deceleration_um_s2 = 0;  // 0 = the unit's max_acceleration
  std::int32_t dwell_ms = 0;            // after the condition, before the next record
  std::int32_t next = 0;                // 1-64, 0 = the chain ends here
  std::int32_t condition = 0;           // a RecordCondition
  std::int32_t condition_value = 0;     // ms (after_time) or nm (at_position)
  std::int32_t mode = 0;                // a RecordMode
  std::int32_t force_n = 0;             // force records: the force to hold, N
};

struct RecordTable {
  std::array<PositionRecord, kRecordCount> records{};
};

namespace detail {

// One field of a record: name suffix, unit, type, range, doc and access.
struct RecordField {
  const char* suffix;
  const char* unit;
  dictionary::ParamType type;
  double min;
  double max;
  const char* doc;
};

inline constexpr RecordField kRecordFields[] = {
    {"target", "nm", dictionary::ParamType::i32, -2e9, 2e9, "record target (absolute or relative)"},
    {"relative", "0/1", dictionary::ParamType::i32, 0, 1,
     "1: relative to the preceding target, 0: absolute"},
    {"velocity", "um/s", dictionary::ParamType::i32, 0, 5e6, "record velocity, 0 = max_velocity"},
    {"acceleration", "um/s^2", dictionary::ParamType::i32, 0, 1e9,
     "record acceleration, 0 = max_acceleration"},
    {"deceleration", "um/s^2", dictionary::ParamType::i32, 0, 1e9,
     "record deceleration, 0 = max_acceleration"},
    {"dwell", "ms", dictionary::ParamType::i32, 0, 600000,
     "wait after the condition before the next record"},
    {"next", "1-64, 0 = end", dictionary::ParamType::i32, 0, kRecordCount,
     "record that follows this one"},
    {"condition", "0 complete, 1 time, 2 position", dictionary::ParamType::i32, 0, 2,
     "when the next record follows: motion complete, after a time, at a position"},
    {"condition_value", "ms or nm", dictionary::ParamType::i32, -2e9, 2e9,
     "the time (condition 1) or position (condition 2)"},
    {"mode", "0 position, 1 force", dictionary::ParamType::i32, 0, 1,
     "1: a force record: approach the target, then press with record.n.force"},
    {"force", "N, + towards larger positions", dictionary::ParamType::i32, -100000, 100000,
     "force records: the force to hold once the target is reached (ramp, window, stroke: the "
     "force block)"},
};
inline constexpr std::size_t kRecordFieldCount = sizeof kRecordFields / sizeof kRecordFields[0];
static_assert(2 * kRecordFieldCount <= kRecordStride);

template <std::size_t F, typename Record>
constexpr auto& record_field(Record& r) {
  if constexpr (F == 0) return r.target_nm;
  if constexpr (F == 1) return r.relative;
  if constexpr (F == 2) return r.velocity_um_s;
  if constexpr (F == 3) return r.acceleration_um_s2;
  if constexpr (F == 4) return r.deceleration_um_s2;
  if constexpr (F == 5) return r.dwell_ms;
  if constexpr (F == 6) return r.next;
  if constexpr (F == 7) return r.condition;
  if constexpr (F == 8) return r.condition_value;
  if constexpr (F == 9) return r.mode;
  if constexpr (F == 10) return r.force_n;
}

template <std::size_t R, std::size_t F>
double record_get(const RecordTable& t) {
  return static_cast<double>(record_field<F>(t.records[R]));
}
template <std::size_t R, std::size_t F>
void record_set(RecordTable& t, double v) {
  record_field<F>(t.records[R]) = static_cast<std::int32_t>(v);
}

// "record.<n>.<suffix>" with n = R + 1, built at compile time into static storage.
template <std::size_t R, std::size_t F>
constexpr auto make_record_name() {
  std::array<char, 40> out{};
  const char* prefix = "record.";
  std::size_t k = 0;
  for (const char* p = prefix; *p != '\0'; ++p) out[k++] = *p;
  const std::size_t n = R + 1;
  if (n >= 10) out[k++] = static_cast<char>('0' + n / 10);
  out[k++] = static_cast<char>('0' + n % 10);
  out[k++] = '.';
  for (const char* p = kRecordFields[F].suffix; *p != '\0'; ++p) out[k++] = *p;
  return out;
}
template <std::size_t R, std::size_t F>
inline constexpr auto kRecordName = make_record_name<R, F>();

template <std::size_t I>
constexpr dictionary::Row<RecordTable> record_row() {
  constexpr std::size_t R = I / kRecordFieldCount;
  constexpr std::size_t F = I % kRecordFieldCount;
  const RecordField& f = kRecordFields[F];
  return {static_cast<std::uint16_t>(R * kRecordStride + 2 * F),
          kRecordName<R, F>.data(),
          f.unit,
          f.type,
          f.min,
          f.max,
          f.doc,
          &record_get<R, F>,
          &record_set<R, F>};
}
template <std::size_t... I>
constexpr std::array<dictionary::Row<RecordTable>, sizeof...(I)> record_rows(
    std::index_sequence<I...>) {
  return {{record_row<I>()...}};
}

}  // namespace detail

// Every record's eleven objects, record by record (address order).
inline constexpr auto kRecordRows =
    detail::record_rows(std::make_index_sequence<kRecordCount * detail::kRecordFieldCount>{});

// The rows' ranges are every rule of a record; this spells out the enum fields for a
// table that did not come through the rows (a host's setup, a test).
constexpr bool valid(const RecordTable& t) {
  for (const PositionRecord& r : t.records) {
    if (r.condition < 0 || r.condition > 2 || r.mode < 0 || r.mode > 1 || r.next < 0 ||
        r.next > static_cast<std::int32_t>(kRecordCount))
      return false;
  }
  return true;
}

}  // namespace servopneu::fw::unit
