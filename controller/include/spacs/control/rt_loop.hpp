// The real-time loop of spacs-controller's realtime mode: a fixed period
// (1 kHz by default) on absolute deadlines (clock_nanosleep TIMER_ABSTIME on
// CLOCK_MONOTONIC), SCHED_FIFO and mlockall when permitted (a clear note when
// not).
//
// Wake-up: the loop sleeps to (deadline - margin) and spins the rest. The
// margin adapts to the machine: it tracks the 99th percentile of the sleep's
// own overshoot (a stochastic quantile estimate, no allocation) plus a small
// guard, clamped to [min_spin_us, max_spin_us]. On a quiet kernel the margin
// settles near the minimum; on a VM whose timer wakes 30-40 us late it grows
// so that ticks still start on time. The spin is bounded by max_spin_us per
// period (and never runs past the deadline), so a FIFO thread cannot starve
// its peers: at most max_spin_us / period of one core.
//
// Missed-deadline policy: a tick that starts after its deadline plus one
// period counts its missed periods as overruns and re-phases to the next
// period boundary on the original grid (no burst of catch-up ticks; the
// controller uses whatever frame is current, so skipping is safe).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <string>

namespace spacs::control {

struct RtLoopOptions {
  double period_s = 0.001;
  double min_spin_us = 10.0;   // margin floor
  double max_spin_us = 150.0;  // margin ceiling: bounds the CPU the spin may burn
  double guard_us = 5.0;       // added to the tracked overshoot quantile
  bool try_realtime = true;    // SCHED_FIFO + mlockall
  int fifo_priority = 40;
};

// Lateness of each tick's start against its deadline, in 1 us bins
// (the last bin collects everything at or beyond kBins - 1 us).
struct LatenessHistogram {
  static constexpr std::size_t kBins = 2000;
  std::array<std::uint64_t, kBins> count{};
  std::uint64_t total = 0;
  void add(double lateness_us);
  // Smallest lateness L (us, bin upper edge) with at least q of ticks <= L.
  double quantile_us(double q) const;
};

struct RtLoopStats {
  std::uint64_t ticks = 0;
  std::uint64_t overruns = 0;
  double max_lateness_us = 0.0;
  double final_margin_us = 0.0;  // the adapted early-wake margin at the end
  double spin_fraction = 0.0;    // time spent spinning / time run
  LatenessHistogram lateness;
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
