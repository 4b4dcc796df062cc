#include "sim/realtime_twin.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace servopneu::sim {

namespace {

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

void sleep_until_ns(std::int64_t deadline_ns) {
  timespec ts{};
  ts.tv_sec = deadline_ns / 1'000'000'000;
  ts.tv_nsec = deadline_ns % 1'000'000'000;
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool ask_for_fifo_priority() {
  sched_param param{};
  param.sched_priority = 50;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
}

// The stack the tick's calls can reach, touched now so that mlockall locks it resident.
[[gnu::noinline]] void prefault_stack() {
  constexpr std::size_t kBytes = 256 * 1024;
  unsigned char reserve[kBytes];
  for (std::size_t i = 0; i < kBytes; i += 4096) reserve[i] = 0;
  // The compiler must believe the bytes are used, or it drops the stores.
  asm volatile("" : : "r"(reserve) : "memory");
}

// VmLck of /proc/self/status, in kB (0 where it cannot be read).
std::uint64_t read_locked_memory_kb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("VmLck:", 0) == 0) return std::strtoull(line.c_str() + 6, nullptr, 10);
  }
  return 0;
}

}  // namespace

// The twin's sensors with the wall clock as the unit's time base.
class RealtimeTwin::WallClockHal final : public TwinHal {
 public:
  explicit WallClockHal(const plant::AxisParams& params) : TwinHal(params), start_ns_(now_ns()) {}
  std::uint32_t micros() const override {
    return static_cast<std::uint32_t>((now_ns() - start_ns_) / 1000);
  }

 private:
  std::int64_t start_ns_;
};

RealtimeTwin::RealtimeTwin(const Scenario& scenario)
    : scenario_(scenario),
      axis_(scenario.axis),
      hal_(std::make_unique<WallClockHal>(scenario.axis)),
      unit_(std::make_unique<SimUnit>()),
      lateness_histogram_(std::make_unique<std::array<std::uint32_t, kHistogramBins>>()) {
  lateness_histogram_->fill(0);
  axis_.reset_at_rest(scenario.demand.from_m);
  hal_->power_up(axis_);
  configure_unit(scenario, *unit_);
  step_ = std::make_unique<LoopStep>(*unit_, *hal_, axis_, scenario.run.period_s,
                                     scenario.controller.computation_delay_s);
}

RealtimeTwin::~RealtimeTwin() = default;

bool RealtimeTwin::lock_memory() {
  if (lock_tried_) return memory_locked_;
  lock_tried_ = true;
  prefault_stack();
  memory_locked_ = mlockall(MCL_CURRENT) == 0;
  return memory_locked_;
}

void RealtimeTwin::run(const std::atomic<bool>& stop, double duration_s) {
  const bool fifo = ask_for_fifo_priority();
  realtime_priority_ = lock_memory() && fifo;
  const auto period_ns = static_cast<std::int64_t>(std::llround(step_->period_s() * 1e9));
  const std::int64_t start_ns = now_ns();
  const double twin_start_s = axis_.state().time_s;
  const std::int64_t end_ns =
      duration_s > 0 ? start_ns + static_cast<std::int64_t>(duration_s * 1e9) : INT64_MAX;
  std::int64_t deadline_ns = start_ns + period_ns;
  while (!stop.load(std::memory_order_relaxed)) {
    sleep_until_ns(deadline_ns);
    const std::int64_t woke_ns = now_ns();
    if (woke_ns >= end_ns) break;
    const std::int64_t late_ns = std::max<std::int64_t>(0, woke_ns - deadline_ns);

    // The PLC's objects came in through the hook between periods (the Modbus mailbox).
    // The twin's time follows the wall clock: a late tick reads where the piston is at
    // the late instant, as on a board, so the unit's measured period and the distance the
    // piston moved in it agree (the plausibility monitor judges one against the other).
    const double tick_time_s = twin_start_s + static_cast<double>(woke_ns - start_ns) * 1e-9;
    step_->tick_at(
        tick_time_s, [](SimUnit&) {},
        [this](SimUnit& unit) {
          if (hook_) hook_(unit);
        });

    const double late_us = static_cast<double>(late_ns) / 1e3;
    const auto bin = std::min<std::size_t>(static_cast<std::size_t>(late_us), kHistogramBins - 1);
    ++(*lateness_histogram_)[bin];
    lateness_max_us_ = std::max(lateness_max_us_, late_us);
    exec_max_us_ = std::max(exec_max_us_, static_cast<double>(now_ns() - woke_ns) / 1e3);
    ticks_.fetch_add(1, std::memory_order_relaxed);
    // Absolute deadlines: a late tick does not shift the schedule; a tick that lost a
    // whole period is a missed deadline and the schedule skips to the next one ahead.
    deadline_ns += period_ns;
    if (now_ns() > deadline_ns) {
      const std::int64_t behind = (now_ns() - deadline_ns) / period_ns + 1;
      missed_.fetch_add(static_cast<std::uint64_t>(behind), std::memory_order_relaxed);
      deadline_ns += behind * period_ns;
    }
  }
  locked_memory_kb_ = read_locked_memory_kb();
}

RealtimeStats RealtimeTwin::stats() const {
  RealtimeStats s;
  s.ticks = ticks_.load();
  s.missed_deadlines = missed_.load();
  s.jitter_max_us = lateness_max_us_;
  s.exec_max_us = exec_max_us_;
  s.realtime_priority = realtime_priority_;
  s.locked_memory_kb = locked_memory_kb_;
  auto percentile = [&](double q) {
    const auto wanted = static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(s.ticks)));
    std::uint64_t seen = 0;
    for (std::size_t bin = 0; bin < kHistogramBins; ++bin) {
      seen += (*lateness_histogram_)[bin];
      if (seen >= wanted && wanted > 0) return static_cast<double>(bin) + 1.0;  // upper edge
    }
    return 0.0;
  };
  s.jitter_p50_us = percentile(0.5);
  s.jitter_p99_us = percentile(0.99);
  s.jitter_p999_us = percentile(0.999);
  return s;
}

}  // namespace servopneu::sim
