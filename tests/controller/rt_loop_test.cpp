// RtLoop: the period grid, the missed-deadline policy and the lateness
// histogram. No timing thresholds (a shared CI machine would flake them):
// the assertions are on counts that follow from the policy itself.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "spacs/bridge/handoff.hpp"
#include "spacs/control/rt_loop.hpp"

namespace spacs::control {
namespace {

TEST(LatenessHistogram, QuantilesAreBinUpperEdges) {
  LatenessHistogram h;
  for (int i = 0; i < 98; ++i) h.add(0.4);  // bin 0
  h.add(12.7);                              // bin 12
  h.add(5000.0);                            // clamped to the last bin
  EXPECT_EQ(h.total, 100u);
  EXPECT_DOUBLE_EQ(h.quantile_us(0.5), 1.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(0.99), 13.0);
  EXPECT_DOUBLE_EQ(h.quantile_us(1.0), static_cast<double>(LatenessHistogram::kBins));
  EXPECT_EQ(h.count[0], 98u);
}

TEST(LatenessHistogram, EmptyIsZero) {
  LatenessHistogram h;
  EXPECT_DOUBLE_EQ(h.quantile_us(0.99), 0.0);
}

TEST(RtLoop, RunsUntilTheTickSaysStopAndKeepsThePeriod) {
  RtLoopOptions o;
  o.period_s = 0.002;
  o.try_realtime = false;
  RtLoop loop(o);
  int calls = 0;
  const std::int64_t t0 = bridge::monotonic_ns();
  const RtLoopStats st = loop.run([&](std::uint64_t) { return ++calls < 50; });
  const double elapsed_s = static_cast<double>(bridge::monotonic_ns() - t0) * 1e-9;
  EXPECT_EQ(calls, 50);
  EXPECT_EQ(st.ticks, 49u);  // the 50th call returned false before being counted
  EXPECT_EQ(st.lateness.total, 49u);
  // 49 full periods were waited (a lower bound that no scheduler can beat).
  EXPECT_GE(elapsed_s, 49 * 0.002 * 0.999);
  EXPECT_GE(st.final_margin_us, o.min_spin_us);
  EXPECT_LE(st.final_margin_us, o.max_spin_us);
  EXPECT_FALSE(st.fifo_granted);
}

TEST(RtLoop, ASlowTickIsCountedAsOverrunsAndTheGridIsKept) {
  RtLoopOptions o;
  o.period_s = 0.001;
  o.try_realtime = false;
  RtLoop loop(o);
  int calls = 0;
  std::uint64_t reported = 0;
  const RtLoopStats st = loop.run([&](std::uint64_t overruns) {
    reported += overruns;
    ++calls;
    // Tick 3 takes 5.5 periods: the loop must skip (not burst-catch-up).
    if (calls == 3) std::this_thread::sleep_for(std::chrono::microseconds(5500));
    return calls < 10;
  });
  EXPECT_EQ(calls, 10);
  // At least 4 whole periods were lost in the slow tick (5 if the wake-up
  // before it was late); every one is reported to the next tick.
  EXPECT_GE(st.overruns, 4u);
  EXPECT_EQ(reported, st.overruns);
}

}  // namespace
}  // namespace spacs::control
