#include "io/modbus/persistence_worker.hpp"

#include <algorithm>

namespace servopneu::io::modbus {

PersistenceWorker::PersistenceWorker(fw::unit::ParameterStore& store)
    : store_(store), thread_([this] { run(); }) {}

PersistenceWorker::~PersistenceWorker() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool PersistenceWorker::try_post(Job job, const std::uint8_t* blob, std::size_t size) {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || busy_ || has_result_ || size > kCapacity) return false;
  std::copy_n(blob, size, buffer_.begin());
  size_ = size;
  job_ = job;
  busy_ = true;
  lock.unlock();
  wake_.notify_one();
  return true;
}

bool PersistenceWorker::try_post_save(const std::uint8_t* blob, std::size_t size) {
  return try_post(Job::save, blob, size);
}

bool PersistenceWorker::try_post_load() {
  return try_post(Job::load, nullptr, 0);
}

bool PersistenceWorker::try_take_result(Result& out) {
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || !has_result_) return false;
  out = result_;
  has_result_ = false;
  return true;
}

void PersistenceWorker::run() {
  std::unique_lock lock(mutex_);
  while (true) {
    wake_.wait(lock, [this] { return stop_ || (busy_ && job_ != Job::none); });
    if (stop_) return;
    const Job job = job_;
    const std::size_t size = size_;
    std::array<std::uint8_t, kCapacity> blob = buffer_;
    lock.unlock();
    // The store call (file I/O, fsync) runs without the lock held.
    Result r;
    r.job = job;
    if (job == Job::save) {
      r.ok = store_.save(blob.data(), size);
    } else {
      r.ok = store_.load(r.data.data(), r.data.size(), r.size);
    }
    lock.lock();
    result_ = r;
    has_result_ = true;
    busy_ = false;
    job_ = Job::none;
  }
}

}  // namespace servopneu::io::modbus
