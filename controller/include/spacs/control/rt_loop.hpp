// The real-time loop of spacs-controller's realtime mode: a fixed period
// (1 kHz by default) on absolute deadlines (clock_nanosleep TIMER_ABSTIME on
// CLOCK_MONOTONIC, then a bounded final spin for the last few tens of
// microseconds), SCHED_FIFO and mlockall when permitted (a clear note when
// not). The spin is bounded (spin_us per period, and never past the deadline)
// so a FIFO thread cannot starve its peers.
//
// Missed-deadline policy: a tick that starts after its deadline plus one
// period counts its missed periods as overruns and re-phases to the next
// period boundary on the original grid (no burst of catch-up ticks; the
// controller uses whatever frame is current, so skipping is safe).
#pragma once

#include <cstdint>
#include <functional>
#include <string>

namespace spacs::control {

struct RtLoopOptions {
  double period_s = 0.001;
  double spin_us = 30.0;
  bool try_realtime = true;  // SCHED_FIFO + mlockall
  int fifo_priority = 40;
};

struct RtLoopStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  double max_lateness_us = 0.0;
  bool fifo_granted = false;
  bool memory_locked = false;
  std::string note;  // what could not be had, and why
};

class RtLoop {
 public:
  explicit RtLoop(RtLoopOptions options);
  // Calls `tick` once per period until it returns false. Returns the stats.
  RtLoopStats run(const std::function<bool(std::uint64_t overruns_this_tick)>& tick);

 private:
  RtLoopOptions options_;
};

}  // namespace spacs::control
