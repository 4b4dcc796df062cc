#pragma once
// What the control tick calls once per tick to connect a PositioningUnit to the host
// links: apply the register requests queued by the Modbus server (or the operating
// window), carry out persistence commands (holding 100) on a worker thread, and publish
// the tick's snapshot for readers on other threads. Nothing here waits: every lock taken
// on the tick side is a try-lock, and anything contended is picked up on the next tick.
//
//   UnitGateway<float> gateway(&store);        // store may be null: save/load then fail
//   ModbusServer server(gateway, options);  server.start();
//   every 2 ms:  unit.tick(hal);  gateway.on_tick(unit);
#include <memory>
#include <mutex>

#include "firmware/unit/positioning_unit.hpp"
#include "io/modbus/persistence_worker.hpp"
#include "io/modbus/register_mailbox.hpp"

namespace servopneu::io::modbus {

template <typename Real = float>
class UnitGateway : public RegisterMailbox {
 public:
  using Snapshot = fw::unit::UnitSnapshot<Real>;

  explicit UnitGateway(fw::unit::ParameterStore* store = nullptr,
                       std::chrono::milliseconds reply_timeout = std::chrono::milliseconds(500))
      : RegisterMailbox(reply_timeout) {
    if (store != nullptr) worker_ = std::make_unique<PersistenceWorker>(*store);
  }

  // `unit` is a PositioningUnit<Real, Law> (any law).
  template <fw::unit::RegisterUnit Unit>
  void on_tick(Unit& unit) {
    serve([&unit](const RegisterRequest& request) { return execute(unit, request); });
    persistence(unit);
    std::unique_lock lock(snapshot_mutex_, std::try_to_lock);
    if (lock.owns_lock()) {
      snapshot_ = unit.snapshot();
      published_ = true;
    }
  }

  // Any thread: the latest published snapshot (false before the first tick).
  bool latest_snapshot(Snapshot& out) const {
    std::lock_guard lock(snapshot_mutex_);
    out = snapshot_;
    return published_;
  }

 private:
  using Command = fw::unit::ParameterCommand;

  template <typename Unit>
  void persistence(Unit& unit) {
    if (command_ == Command::none) {
      command_ = unit.take_parameter_command();
      posted_ = false;
    }
    if (command_ == Command::none) return;
    if (!worker_) {
      unit.finish_parameter_command(command_, false);
      command_ = Command::none;
      return;
    }
    if (!posted_) {
      if (command_ == Command::save) {
        std::uint8_t blob[Unit::kBlobSize];
        const std::size_t size = unit.save_parameter_blob(blob, sizeof blob);
        posted_ = worker_->try_post_save(blob, size);
      } else {
        posted_ = worker_->try_post_load();
      }
      return;
    }
    if (!worker_->try_take_result(result_)) return;
    bool ok = result_.ok;
    if (ok && result_.job == PersistenceWorker::Job::load) {
      ok = unit.load_parameter_blob(result_.data.data(), result_.size);
    }
    unit.finish_parameter_command(command_, ok);
    command_ = Command::none;
  }

  std::unique_ptr<PersistenceWorker> worker_;
  PersistenceWorker::Result result_{};
  Command command_ = Command::none;
  bool posted_ = false;
  mutable std::mutex snapshot_mutex_;
  Snapshot snapshot_{};
  bool published_ = false;
};

}  // namespace servopneu::io::modbus
