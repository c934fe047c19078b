#include "spacs/control/rt_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstring>

#include "spacs/bridge/handoff.hpp"

namespace spacs::control {

RtLoop::RtLoop(RtLoopOptions options) : options_(options) {}

namespace {
timespec to_timespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000);
  ts.tv_nsec = static_cast<long>(ns % 1000000000);
  return ts;
}
}  // namespace

RtLoopStats RtLoop::run(const std::function<bool(std::uint64_t)>& tick) {
  RtLoopStats st;
  int old_policy = SCHED_OTHER;
  sched_param old_param{};
  pthread_getschedparam(pthread_self(), &old_policy, &old_param);
  if (options_.try_realtime) {
    sched_param p{};
    p.sched_priority = options_.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p);
    st.fifo_granted = rc == 0;
    if (rc != 0) st.note += std::string("SCHED_FIFO not granted (") + std::strerror(rc) + "); ";
    st.memory_locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!st.memory_locked) st.note += std::string("mlockall refused (") + std::strerror(errno) + "); ";
    if (!st.note.empty()) st.note += "running with normal scheduling: expect jitter";
  }
  const std::int64_t period_ns = static_cast<std::int64_t>(options_.period_s * 1e9);
  const std::int64_t spin_ns = static_cast<std::int64_t>(options_.spin_us * 1e3);
  std::int64_t deadline = bridge::monotonic_ns() + period_ns;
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
    // Sleep to just before the deadline, then spin the remainder (bounded).
    const std::int64_t wake = deadline - spin_ns;
    if (wake > bridge::monotonic_ns()) {
      const timespec ts = to_timespec(wake);
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
      }
    }
    while (bridge::monotonic_ns() < deadline) bridge::cpu_relax();
    const double late_us = static_cast<double>(bridge::monotonic_ns() - deadline) * 1e-3;
    if (late_us > st.max_lateness_us) st.max_lateness_us = late_us;
    deadline += period_ns;
  }
  if (st.fifo_granted) pthread_setschedparam(pthread_self(), old_policy, &old_param);
  if (st.memory_locked) munlockall();
  return st;
}

}  // namespace spacs::control
