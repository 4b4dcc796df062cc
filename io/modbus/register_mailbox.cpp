#include "io/modbus/register_mailbox.hpp"

namespace servopneu::io::modbus {

RegisterReply RegisterMailbox::transact(const RegisterRequest& request) {
  RegisterReply busy;
  busy.exception = ModbusException::server_device_busy;
  const auto deadline = std::chrono::steady_clock::now() + reply_timeout_;
  std::unique_lock lock(mutex_);
  Slot* slot = nullptr;
  while (slot == nullptr) {
    for (Slot& s : slots_) {
      if (s.state == SlotState::free) {
        slot = &s;
        break;
      }
    }
    if (slot == nullptr && slot_free_.wait_until(lock, deadline) == std::cv_status::timeout) {
      return busy;
    }
  }
  slot->request = request;
  slot->state = SlotState::queued;
  const bool served =
      done_.wait_until(lock, deadline, [slot] { return slot->state == SlotState::done; });
  // Either way the slot is ours to free: a queued one is withdrawn unserved.
  RegisterReply reply = served ? slot->reply : busy;
  slot->state = SlotState::free;
  lock.unlock();
  slot_free_.notify_one();
  return reply;
}

}  // namespace servopneu::io::modbus
