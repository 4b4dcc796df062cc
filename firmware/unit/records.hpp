#pragma once
// The record-select mode (mode of operation -2, docs/plc.md "Position records"): which
// record of the table runs and when the next one follows. Started by a record number
// (holding 17) at controlword bit 4's rising edge; each record's move starts when the
// record does; its condition (motion complete, a time after its start, a position passed
// towards its target), then its dwell, hand over to its next record, or end the chain.
// The unit turns each started record into a set-point (relative records add to the
// preceding target) and reports back where the move started and where it goes.
#include <cstdint>

#include "firmware/unit/record_objects.hpp"
#include "firmware/unit/supervision/dwell_timer.hpp"
#include "firmware/unit/supervision/monitors.hpp"

namespace servopneu::fw::unit {

enum class RecordStatus : std::uint8_t {
  idle,         // no chain started: statusword 13/12/10 = 0/0/1
  running,      // a record's move or dwell under way: 0/x/0 (12: start acknowledged)
  done,         // the last record's condition and dwell are over: 0/x/1
  error,        // a record number out of range: 1/x/1
  interrupted,  // halt, a mode change, disable, quick stop, fault: 0/x/1 once stopped
};

class RecordSequencer {
 public:
  // Record `number` (1-64) first; nullptr (status error) when it cannot run.
  const PositionRecord* start(const RecordTable& table, std::int32_t number) {
    status_ = RecordStatus::running;
    return enter(table, number);
  }

  // The unit started the current record's move: from `position_nm` to `target_nm`.
  void began(std::int32_t position_nm, std::int32_t target_nm) {
    start_nm_ = position_nm;
    target_nm_ = target_nm;
    since_start_us_ = 0;
    dwelling_ = false;
    dwell_timer_.reset();
  }

  // One tick: `reached` is the running move's target reached. Returns the next record
  // when the current one hands over (the unit starts its move and calls began()), else
  // nullptr; the chain's end and errors show in status().
  const PositionRecord* update(const RecordTable& table, bool reached, std::int32_t position_nm,
                               std::uint32_t elapsed_us) {
    if (status_ != RecordStatus::running) return nullptr;
    const PositionRecord& r = table.records[static_cast<std::size_t>(number_ - 1)];
    since_start_us_ += elapsed_us;
    if (!dwelling_ && condition_met(r, reached, position_nm)) dwelling_ = true;
    if (!dwelling_) return nullptr;
    if (!dwell_timer_.update(true, elapsed_us, ms_to_us(static_cast<std::uint32_t>(r.dwell_ms))))
      return nullptr;
    if (r.next == 0) {
      status_ = RecordStatus::done;
      return nullptr;
    }
    return enter(table, r.next);
  }

  void abort() {
    if (status_ == RecordStatus::running) status_ = RecordStatus::interrupted;
  }

  RecordStatus status() const { return status_; }
  // The record under way (or the last one), 0 before the first start.
  std::int32_t number() const { return number_; }
  // Records started since the chain began (the first one counts), for the PLC's view.
  std::uint32_t started_count() const { return started_count_; }

 private:
  const PositionRecord* enter(const RecordTable& table, std::int32_t number) {
    if (number < 1 || number > static_cast<std::int32_t>(kRecordCount)) {
      status_ = RecordStatus::error;
      return nullptr;
    }
    const PositionRecord& r = table.records[static_cast<std::size_t>(number - 1)];
    number_ = number;
    started_count_ = status_ == RecordStatus::running && dwelling_ ? started_count_ + 1 : 1;
    dwelling_ = false;
    return &r;
  }

  bool condition_met(const PositionRecord& r, bool reached, std::int32_t position_nm) const {
    switch (static_cast<RecordCondition>(r.condition)) {
      case RecordCondition::motion_complete:
        return reached;
      case RecordCondition::after_time:
        return since_start_us_ >= std::uint64_t{ms_to_us(static_cast<std::uint32_t>(
                                      r.condition_value < 0 ? 0 : r.condition_value))};
      case RecordCondition::at_position: {
        // Passed towards the target: beyond the value seen from where the move started.
        const std::int64_t dir = target_nm_ >= start_nm_ ? 1 : -1;
        return (std::int64_t{position_nm} - r.condition_value) * dir >= 0;
      }
    }
    return false;
  }

  RecordStatus status_ = RecordStatus::idle;
  std::int32_t number_ = 0;
  std::uint32_t started_count_ = 0;
  std::int32_t start_nm_ = 0;
  std::int32_t target_nm_ = 0;
  std::uint64_t since_start_us_ = 0;
  bool dwelling_ = false;
  DwellTimer dwell_timer_{};
};

}  // namespace servopneu::fw::unit
