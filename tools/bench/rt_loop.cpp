// The real-time loop of spacs-controller at 1 kHz over a sustained run:
// wake-up latency and overruns, with SCHED_FIFO (when granted) and without.
//
// Lateness of tick k is its wake-up time minus its deadline on the loop's
// grid; the grid's origin is taken as the earliest (wake-up - k * period) of
// the run, so the figures are exact up to the best wake-up's own lateness.
#include <chrono>

#include "bench.hpp"
#include "spacs/control/rt_loop.hpp"

namespace spacs::bench {
namespace {

struct RtFigures {
  bool fifo = false;
  double p50 = 0, p99 = 0, p999 = 0, max = 0;
  std::uint64_t overruns = 0;
  std::string note;
};

RtFigures measure(double seconds, bool try_fifo) {
  control::RtLoopOptions options;
  options.period_s = 0.001;
  options.try_realtime = try_fifo;
  control::RtLoop loop(options);
  const auto ticks = static_cast<std::uint64_t>(seconds / options.period_s);
  std::vector<double> wake_ns;  // wake-up time minus n * period
  wake_ns.reserve(ticks);
  std::uint64_t n = 0;
  std::int64_t first = 0;
  const control::RtLoopStats stats = loop.run([&](std::uint64_t overruns_this_tick) {
    const std::int64_t now = now_ns();
    if (wake_ns.empty()) first = now;
    n += overruns_this_tick;
    wake_ns.push_back(static_cast<double>(now - first) - static_cast<double>(n) * 1e6);
    ++n;
    return wake_ns.size() < ticks;
  });
  double origin = wake_ns.empty() ? 0 : wake_ns.front();
  for (double w : wake_ns) origin = std::min(origin, w);
  std::vector<double> lateness_us;
  lateness_us.reserve(wake_ns.size());
  for (double w : wake_ns) lateness_us.push_back((w - origin) / 1000.0);
  RtFigures f;
  f.fifo = stats.fifo_granted;
  f.note = stats.note;
  f.overruns = stats.overruns;
  f.p50 = percentile(lateness_us, 0.5);
  f.p99 = percentile(lateness_us, 0.99);
  f.p999 = percentile(lateness_us, 0.999);
  f.max = lateness_us.empty() ? 0 : lateness_us.back();
  return f;
}

}  // namespace

void bench_rt_loop(const BenchConfig& c, nlohmann::json& out) {
  const double seconds = c.quick ? 1.0 : 10.0;
  const RtFigures fifo = measure(seconds, true);
  const RtFigures plain = measure(seconds, false);
  const RtFigures& headline = fifo.fifo ? fifo : plain;
  out["rt_loop_fifo_granted"] = fifo.fifo;
  out["rt_loop_p50_wakeup_us"] = headline.p50;
  out["rt_loop_p99_wakeup_us"] = headline.p99;
  out["rt_loop_p999_wakeup_us"] = headline.p999;
  out["rt_loop_max_wakeup_us"] = headline.max;
  out["rt_loop_overruns"] = headline.overruns;
  out["rt_loop_without_fifo"] = {{"p50_wakeup_us", plain.p50}, {"p99_wakeup_us", plain.p99},
                                 {"p999_wakeup_us", plain.p999}, {"max_wakeup_us", plain.max},
                                 {"overruns", plain.overruns}};
  if (!fifo.fifo) out["rt_loop_note"] = fifo.note;
}

}  // namespace spacs::bench
