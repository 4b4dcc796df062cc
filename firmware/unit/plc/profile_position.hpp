#pragma once
// Profile Position mode (CiA 402 mode 1): the set-point handshake of controlword bit 4
// and statusword bit 12, absolute/relative targets, the software-limit clamp (bit 11)
// and single-set-point buffering (bit 5 = 0). Integer nanometres throughout, so a
// relative move adds exactly what the PLC wrote.
//
// Positioning option (0x60F2 bits 0-1 = 00): a relative target is relative to the
// preceding target (the buffered one if there is one), not to the actual position, so a
// sequence of relative moves never accumulates the following error.
#include <algorithm>
#include <cstdint>

#include "firmware/unit/plc/cia402.hpp"

namespace servopneu::fw::unit {

// A move as the PLC requested it (holding registers 2-9). 0 in a profile field means the
// unit's maximum.
struct MoveRequest {
  std::int32_t target_nm = 0;
  std::uint32_t velocity_um_s = 0;
  std::uint32_t acceleration_um_s2 = 0;
  std::uint32_t deceleration_um_s2 = 0;
};

struct SetPoint {
  std::int32_t target_nm = 0;  // absolute, already clamped
  std::uint32_t velocity_um_s = 0;
  std::uint32_t acceleration_um_s2 = 0;
  std::uint32_t deceleration_um_s2 = 0;
  bool clamped = false;
};

struct PositionLimits {
  std::int32_t min_nm = 0;
  std::int32_t max_nm = 0;
};

class ProfilePosition {
 public:
  // Entering Operation enabled: hold the present position, forget any handshake state.
  // Bit 4 as it is now counts as already seen: a set-point needs a rising edge while
  // enabled, so a controlword that arrives with bit 4 set does not start a move.
  void hold(std::int32_t position_nm, std::uint16_t controlword = 0) {
    last_bit4_ = (controlword & cw::new_set_point) != 0;
    active_ = SetPoint{};
    active_.target_nm = position_nm;
    buffered_valid_ = false;
    request_pending_ = false;
    acknowledged_ = false;
    limit_active_ = false;
    generation_ += 1;
  }

  // One tick. `move_done`: the demand has arrived at the active target. Returns true when
  // the active set-point changed (the demand generator must restart towards it).
  bool step(std::uint16_t controlword, const MoveRequest& request, const PositionLimits& limits,
            bool move_done) {
    const bool bit4 = (controlword & cw::new_set_point) != 0;
    if (bit4 && !last_bit4_) request_pending_ = true;
    last_bit4_ = bit4;
    if (!bit4) {
      request_pending_ = false;
      acknowledged_ = false;
    }
    bool changed = false;
    if (buffered_valid_ && move_done) {
      active_ = buffered_;
      buffered_valid_ = false;
      changed = true;
      move_done = false;
    }
    if (request_pending_) {
      const bool immediately = (controlword & cw::change_set_immediately) != 0;
      const bool relative = (controlword & cw::relative) != 0;
      if (immediately || !buffered_valid_) {
        const SetPoint& base = buffered_valid_ ? buffered_ : active_;
        const SetPoint next = make_set_point(request, relative, base.target_nm, limits);
        if (immediately || move_done) {
          active_ = next;
          buffered_valid_ = false;
          changed = true;
        } else {
          buffered_ = next;
          buffered_valid_ = true;
        }
        limit_active_ = next.clamped;
        request_pending_ = false;
        acknowledged_ = true;
      }
    }
    if (changed) generation_ += 1;
    return changed;
  }

  // A set-point from elsewhere (a position record) becomes the active one: target reached
  // and relative records are then judged against it as against a PLC set-point.
  void command(const SetPoint& point) {
    active_ = point;
    buffered_valid_ = false;
    limit_active_ = point.clamped;
    generation_ += 1;
  }

  const SetPoint& active() const { return active_; }
  bool has_buffered() const { return buffered_valid_; }
  bool acknowledged() const { return acknowledged_; }  // statusword bit 12
  bool limit_active() const { return limit_active_; }  // statusword bit 11
  std::uint32_t generation() const { return generation_; }

  static SetPoint make_set_point(const MoveRequest& request, bool relative, std::int32_t base_nm,
                                 const PositionLimits& limits) {
    const std::int64_t wanted =
        relative ? std::int64_t{base_nm} + std::int64_t{request.target_nm} : request.target_nm;
    const std::int64_t clamped = std::clamp<std::int64_t>(wanted, limits.min_nm, limits.max_nm);
    SetPoint point;
    point.target_nm = static_cast<std::int32_t>(clamped);
    point.velocity_um_s = request.velocity_um_s;
    point.acceleration_um_s2 = request.acceleration_um_s2;
    point.deceleration_um_s2 = request.deceleration_um_s2;
    point.clamped = clamped != wanted;
    return point;
  }

 private:
  SetPoint active_{};
  SetPoint buffered_{};
  bool buffered_valid_ = false;
  bool request_pending_ = false;
  bool acknowledged_ = false;
  bool limit_active_ = false;
  bool last_bit4_ = false;
  std::uint32_t generation_ = 0;
};

}  // namespace servopneu::fw::unit
