#pragma once
// Hands register requests from network threads to the control tick and the replies back.
// The tick side never waits: it try-locks, and if a network thread holds the lock (only
// ever for a copy) it serves the queue on the next tick. Network threads wait for their
// reply up to a timeout; a request the tick has not started by then is withdrawn and
// answered "server busy" (06), so a timed-out write is never applied behind the client's
// back.
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <mutex>

#include "io/modbus/register_request.hpp"

namespace servopneu::io::modbus {

class RegisterMailbox {
 public:
  explicit RegisterMailbox(std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(500))
      : reply_timeout_(reply_timeout) {}
  RegisterMailbox(const RegisterMailbox&) = delete;
  RegisterMailbox& operator=(const RegisterMailbox&) = delete;

  // Network side, any thread.
  RegisterReply transact(const RegisterRequest& request);

  // Tick side: serves every queued request with handler(request) -> RegisterReply.
  template <typename Handler>
  void serve(Handler&& handler) {
    std::unique_lock lock(mutex_, std::try_to_lock);
    if (!lock.owns_lock()) return;
    bool served = false;
    for (Slot& slot : slots_) {
      if (slot.state != SlotState::queued) continue;
      slot.reply = handler(slot.request);
      slot.state = SlotState::done;
      served = true;
    }
    lock.unlock();
    if (served) done_.notify_all();
  }

  std::chrono::milliseconds reply_timeout() const { return reply_timeout_; }

 private:
  enum class SlotState { free, queued, done };
  struct Slot {
    SlotState state = SlotState::free;
    RegisterRequest request{};
    RegisterReply reply{};
  };
  static constexpr std::size_t kSlots = 16;  // more concurrent clients wait for a slot

  std::chrono::milliseconds reply_timeout_;
  std::mutex mutex_;
  std::condition_variable done_;
  std::condition_variable slot_free_;
  std::array<Slot, kSlots> slots_{};
};

}  // namespace servopneu::io::modbus
