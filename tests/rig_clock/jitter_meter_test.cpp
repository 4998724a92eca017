// Jitter statistics against hand-computed values: |period - nominal| per output.
#include "rig/clock/jitter_meter.hpp"

#include <gtest/gtest.h>

namespace rig::clock {
namespace {

TEST(JitterMeter, PercentilesOfThePeriodError) {
  JitterMeter m;
  const int d = m.add_device("fc", 10'000'000);
  // 101 outputs: periods 10 ms except one 13 ms and one 7 ms pair, and 98 exact.
  std::int64_t t = 0;
  m.record(d, t);
  for (int i = 0; i < 100; ++i) {
    t += (i == 50) ? 13'000'000 : (i == 51 ? 7'000'000 : 10'000'000);
    m.record(d, t);
  }
  const JitterStats s = m.report(d);
  EXPECT_EQ(s.outputs, 101);
  EXPECT_EQ(s.p50_ns, 0.0);
  EXPECT_EQ(s.p99_ns, 3'000'000.0);  // 2 of 100 samples are 3 ms
  EXPECT_EQ(s.max_ns, 3'000'000.0);
  EXPECT_DOUBLE_EQ(s.mean_period_ns, 10'000'000.0);
}

TEST(JitterMeter, PercentileIsNearestRank) {
  EXPECT_EQ(percentile({5, 1, 4, 2, 3}, 50.0), 3.0);
  EXPECT_EQ(percentile({5, 1, 4, 2, 3}, 100.0), 5.0);
  EXPECT_EQ(percentile({5, 1, 4, 2, 3}, 0.0), 1.0);
  EXPECT_EQ(percentile({}, 50.0), 0.0);
}

}  // namespace
}  // namespace rig::clock
