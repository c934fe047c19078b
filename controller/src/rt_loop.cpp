#include "spacs/control/rt_loop.hpp"

#ifdef _WIN32
#include <windows.h>
#else
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>
#endif

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "spacs/bridge/handoff.hpp"

namespace spacs::control {

void LatenessHistogram::add(double lateness_us) {
  const double clamped = std::clamp(lateness_us, 0.0, static_cast<double>(kBins - 1));
  ++count[static_cast<std::size_t>(clamped)];
  ++total;
}

double LatenessHistogram::quantile_us(double q) const {
  if (total == 0) return 0.0;
  const auto needed = static_cast<std::uint64_t>(q * static_cast<double>(total) + 0.5);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += count[i];
    if (seen >= needed && seen > 0) return static_cast<double>(i + 1);
  }
  return static_cast<double>(kBins);
}

RtLoop::RtLoop(RtLoopOptions options) : options_(options) {}

namespace {

// The platform's part: real-time scheduling and an absolute-deadline sleep
// on the clock bridge::monotonic_ns() reads.
#ifdef _WIN32
// Windows: THREAD_PRIORITY_TIME_CRITICAL, and a high-resolution waitable
// timer (Windows 10 1803+) for the sleep; without one, a yielding spin.
class PlatformClock {
 public:
  void enter_realtime(const RtLoopOptions& o, RtLoopStats& st) {
    thread_ = GetCurrentThread();
    old_priority_ = GetThreadPriority(thread_);
    if (o.try_realtime) {
      st.fifo_granted = SetThreadPriority(thread_, THREAD_PRIORITY_TIME_CRITICAL) != 0;
      if (!st.fifo_granted) st.note += "THREAD_PRIORITY_TIME_CRITICAL not granted; ";
    }
    constexpr DWORD kHighResolution = 0x00000002;  // CREATE_WAITABLE_TIMER_HIGH_RESOLUTION
    timer_ = CreateWaitableTimerExW(nullptr, nullptr, kHighResolution, TIMER_ALL_ACCESS);
    if (timer_ == nullptr) st.note += "no high-resolution waitable timer: the loop spins (yielding) between ticks; ";
  }
  void leave_realtime(const RtLoopStats& st) {
    if (st.fifo_granted) SetThreadPriority(thread_, old_priority_);
    if (timer_ != nullptr) CloseHandle(timer_);
  }
  void sleep_until(std::int64_t wake_ns) {
    const std::int64_t remaining = wake_ns - bridge::monotonic_ns();
    if (remaining <= 0) return;
    if (timer_ != nullptr) {
      LARGE_INTEGER due;
      due.QuadPart = -(remaining / 100);  // relative, in 100 ns units
      if (SetWaitableTimerEx(timer_, &due, 0, nullptr, nullptr, nullptr, 0) != 0) {
        WaitForSingleObject(timer_, INFINITE);
        return;
      }
    }
    while (bridge::monotonic_ns() < wake_ns) SwitchToThread();
  }

 private:
  HANDLE thread_ = nullptr;
  HANDLE timer_ = nullptr;
  int old_priority_ = THREAD_PRIORITY_NORMAL;
};
#else
// Linux: SCHED_FIFO and mlockall, clock_nanosleep(TIMER_ABSTIME) on CLOCK_MONOTONIC.
class PlatformClock {
 public:
  void enter_realtime(const RtLoopOptions& o, RtLoopStats& st) {
    pthread_getschedparam(pthread_self(), &old_policy_, &old_param_);
    if (!o.try_realtime) return;
    sched_param p{};
    p.sched_priority = o.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    st.fifo_granted = rc == 0;
    if (rc != 0) st.note += std::string("SCHED_FIFO not granted (") + std::strerror(rc) + "); ";
    st.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!st.memory_locked) st.note += std::string("mlockall refused (") + std::strerror(errno) + "); ";
  }
  void leave_realtime(const RtLoopStats& st) {
    if (st.fifo_granted) pthread_setschedparam(pthread_self(), old_policy_, &old_param_);
    if (st.memory_locked) munlockall();
  }
  static void sleep_until(std::int64_t wake_ns) {
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(wake_ns / 1000000000);
    ts.tv_nsec = static_cast<long>(wake_ns % 1000000000);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
    }
  }

 private:
  int old_policy_ = SCHED_OTHER;
  sched_param old_param_{};
};
#endif

// Stochastic estimate of the q-quantile of a stream (Robbins-Monro): step up
// by q*eta when a sample lies above the estimate, down by (1-q)*eta when
// below; the fixed point has a fraction q of samples below. O(1), no memory.
class QuantileTracker {
 public:
  QuantileTracker(double q, double eta_ns, double initial_ns) : q_(q), eta_(eta_ns), est_(initial_ns) {}
  void add(double x_ns) { est_ += x_ns > est_ ? q_ * eta_ : -(1.0 - q_) * eta_; }
  double value_ns() const { return est_; }

 private:
  double q_, eta_, est_;
};

}  // namespace

RtLoopStats RtLoop::run(const std::function<bool(std::uint64_t)>& tick) {
  RtLoopStats st;
  PlatformClock platform;
  platform.enter_realtime(options_, st);
  if (!st.note.empty()) st.note += "expect jitter";
  const auto period_ns = static_cast<std::int64_t>(options_.period_s * 1e9);
  const double min_margin_ns = options_.min_spin_us * 1e3;
  const double max_margin_ns = std::min(options_.max_spin_us * 1e3, 0.5 * static_cast<double>(period_ns));
  const double guard_ns = options_.guard_us * 1e3;
  // The estimate moves ~1 us per outlier: converges within a few hundred ms.
  QuantileTracker overshoot_p99(0.99, 1000.0, min_margin_ns);
  double margin_ns = min_margin_ns;
  std::int64_t spin_total_ns = 0;
  const std::int64_t start = bridge::monotonic_ns();
  std::int64_t deadline = start + period_ns;
  std::uint64_t pending_overruns = 0;
  for (;;) {
    if (!tick(pending_overruns)) break;
    pending_overruns = 0;
    ++st.ticks;
    const std::int64_t now = bridge::monotonic_ns();
    if (now > deadline + period_ns) {
      // Missed: count the whole periods lost and re-phase on the grid.
      const std::int64_t missed = (now - deadline) / period_ns;
      pending_overruns = static_cast<std::uint64_t>(missed);
      st.overruns += pending_overruns;
      deadline += missed * period_ns;
    }
    const auto wake = deadline - static_cast<std::int64_t>(margin_ns);
    if (wake > bridge::monotonic_ns()) {
      platform.sleep_until(wake);
      const std::int64_t woke = bridge::monotonic_ns();
      overshoot_p99.add(static_cast<double>(woke - wake));
      margin_ns = std::clamp(overshoot_p99.value_ns() + guard_ns, min_margin_ns, max_margin_ns);
    }
    const std::int64_t spin_from = bridge::monotonic_ns();
    while (bridge::monotonic_ns() < deadline) bridge::cpu_relax();
    const std::int64_t started = bridge::monotonic_ns();
    if (started > spin_from) spin_total_ns += std::min(started, deadline) - std::min(spin_from, deadline);
    const double late_us = static_cast<double>(started - deadline) * 1e-3;
    st.lateness.add(late_us);
    if (late_us > st.max_lateness_us) st.max_lateness_us = late_us;
    deadline += period_ns;
  }
  const std::int64_t elapsed = bridge::monotonic_ns() - start;
  st.final_margin_us = margin_ns * 1e-3;
  st.spin_fraction = elapsed > 0 ? static_cast<double>(spin_total_ns) / static_cast<double>(elapsed) : 0.0;
  platform.leave_realtime(st);
  return st;
}

}  // namespace spacs::control
