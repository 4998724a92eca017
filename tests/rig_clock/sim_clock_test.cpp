// Pacing against a manual wall clock: lockstep never sleeps; realtime keeps
// wall = sim; scaled:N keeps wall = sim / N; slow steps count as overruns and
// the clock never skips simulated steps to catch up.
#include "rig/clock/sim_clock.hpp"

#include <gtest/gtest.h>

namespace rig::clock {
namespace {

constexpr std::int64_t kMs = 1'000'000;

TEST(SimClock, LockstepNeverSleeps) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("lockstep"), kMs, wall);
  for (int i = 0; i < 1000; ++i) clock.advance();
  EXPECT_EQ(clock.now_ns(), 1000 * kMs);
  EXPECT_EQ(wall.now_ns(), 0);
  EXPECT_EQ(wall.sleeps(), 0);
}

TEST(SimClock, RealtimeFollowsTheWallClock) {
  ManualWallClock wall;
  wall.advance_ns(123 * kMs);  // arbitrary epoch
  SimClock clock(ClockMode::parse("realtime"), kMs, wall);
  for (int i = 0; i < 500; ++i) {
    wall.advance_ns(kMs / 4);  // work takes a quarter step
    clock.advance();
    EXPECT_EQ(wall.now_ns() - 123 * kMs, clock.now_ns());
  }
  EXPECT_EQ(clock.overruns(), 0);
}

TEST(SimClock, ScaledRunsNTimesFaster) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("scaled:4"), kMs, wall);
  for (int i = 0; i < 400; ++i) clock.advance();
  EXPECT_EQ(clock.now_ns(), 400 * kMs);
  EXPECT_EQ(wall.now_ns(), 100 * kMs);
}

TEST(SimClock, SlowStepsAreOverrunsAndNoStepIsSkipped) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("realtime"), kMs, wall);
  for (int i = 0; i < 100; ++i) {
    wall.advance_ns(i == 10 ? 5 * kMs : kMs / 2);  // one step takes five steps of wall time
    clock.advance();
  }
  EXPECT_EQ(clock.steps(), 100);
  EXPECT_GE(clock.overruns(), 1);
  EXPECT_GE(clock.max_lag_ns(), 3 * kMs);
  EXPECT_EQ(wall.now_ns(), 100 * kMs) << "caught up by not sleeping, then paced again";
}

}  // namespace
}  // namespace rig::clock
