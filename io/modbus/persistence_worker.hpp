#pragma once
// Runs ParameterStore load/save on its own thread, so that the control tick only copies a
// blob in or out (fixed buffers, try-lock, no waiting) and an fsync never delays a tick.
#include <array>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <thread>

#include "firmware/unit/parameters/parameter_blob.hpp"
#include "firmware/unit/parameters/parameter_store.hpp"

namespace servopneu::io::modbus {

class PersistenceWorker {
 public:
  // The unit's whole blob (6 bytes per parameter object: with the 64 position records it
  // outgrew the 4096 bytes this once was, and every save stayed pending).
  static constexpr std::size_t kCapacity = fw::unit::kParameterBlobSize<float>;
  enum class Job : std::uint8_t { none, save, load };
  struct Result {
    Job job = Job::none;
    bool ok = false;
    std::size_t size = 0;
    std::array<std::uint8_t, kCapacity> data{};  // the loaded blob
  };

  explicit PersistenceWorker(fw::unit::ParameterStore& store);
  ~PersistenceWorker();
  PersistenceWorker(const PersistenceWorker&) = delete;
  PersistenceWorker& operator=(const PersistenceWorker&) = delete;

  // Tick side, never blocking: false when a job is running or the lock is contended.
  bool try_post_save(const std::uint8_t* blob, std::size_t size);
  bool try_post_load();
  // Tick side, never blocking: moves a finished job's result out.
  bool try_take_result(Result& out);

 private:
  bool try_post(Job job, const std::uint8_t* blob, std::size_t size);
  void run();

  fw::unit::ParameterStore& store_;
  std::mutex mutex_;
  std::condition_variable wake_;
  Job job_ = Job::none;
  bool busy_ = false;
  bool has_result_ = false;
  bool stop_ = false;
  std::size_t size_ = 0;
  std::array<std::uint8_t, kCapacity> buffer_{};
  Result result_{};
  std::thread thread_;
};

}  // namespace servopneu::io::modbus
