// Output order inside a control period: every output stamped in (t - P, t],
// sorted by stamp, equal stamps by rank, so the FC broadcast closes the period.
#include "rig/clock/output_schedule.hpp"

#include <gtest/gtest.h>

namespace rig::clock {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(OutputSchedule, FcBroadcastClosesEveryControlPeriod) {
  OutputSchedule s;
  const int camera = s.add_device("camera_bottom", 25 * kMs, 0, 0);  // 40 Hz
  const int feet = s.add_device("foot_switches", 20 * kMs, 0, 1);    // 50 Hz
  const int lidar = s.add_device("payload_status", 10 * kMs, 0, 2);  // 100 Hz
  const int fc = s.add_device("fc_broadcast", 10 * kMs, 0, 100);     // 100 Hz, last
  int counts[4] = {0, 0, 0, 0};
  for (std::int64_t k = 0; k < 50; ++k) {  // one second of 50 Hz periods
    std::vector<DueOutput> out;
    s.due(k * 20 * kMs, (k + 1) * 20 * kMs, out);
    ASSERT_FALSE(out.empty());
    EXPECT_EQ(out.back().device, fc);
    EXPECT_EQ(out.back().stamp_ns, (k + 1) * 20 * kMs);
    for (std::size_t i = 0; i < out.size(); ++i) {
      EXPECT_GT(out[i].stamp_ns, k * 20 * kMs);
      EXPECT_LE(out[i].stamp_ns, (k + 1) * 20 * kMs);
      if (i > 0) {
        EXPECT_LE(out[i - 1].stamp_ns, out[i].stamp_ns);
      }
      ++counts[out[i].device];
    }
  }
  EXPECT_EQ(counts[camera], 40);
  EXPECT_EQ(counts[feet], 50);
  EXPECT_EQ(counts[lidar], 100);
  EXPECT_EQ(counts[fc], 100);
}

TEST(OutputSchedule, PhaseShiftsStamps) {
  OutputSchedule s;
  s.add_device("radio", 100 * kMs, 30 * kMs, 0);
  std::vector<DueOutput> out;
  s.due(0, 250 * kMs, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].stamp_ns, 30 * kMs);
  EXPECT_EQ(out[2].stamp_ns, 230 * kMs);
}

}  // namespace
}  // namespace rig::clock
