// The control period end to end with fake autonomies on threads: outputs are
// written when simulated time reaches their stamps, the FC broadcast last; the
// loop waits for replies (bounded), counts a slow autonomy's missed deadline
// and goes on; in realtime the output periods' jitter is measured.
#include "rig/clock/control_loop.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace rig::clock {
namespace {

using namespace std::chrono_literals;
constexpr std::int64_t kMs = 1'000'000;

// A fake autonomy: waits for each period's FC broadcast, thinks, replies. In its slow
// period it replies only once released (after the loop gave up on it): no race with the
// loop's timeout however loaded the machine is.
class FakeAutonomy {
 public:
  FakeAutonomy(LockstepBarrier& b, int id, std::int64_t slow_period)
      : barrier_(b), id_(id), slow_period_(slow_period), thread_([this] { run(); }) {}
  ~FakeAutonomy() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
      released_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  //! Lets the slow period's reply go.
  void release() {
    {
      std::lock_guard<std::mutex> l(m_);
      released_ = true;
    }
    cv_.notify_all();
  }
  void broadcast(std::int64_t period) {
    {
      std::lock_guard<std::mutex> l(m_);
      latest_ = period;
    }
    cv_.notify_all();
  }

 private:
  void run() {
    std::int64_t done = -1;
    for (;;) {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return stop_ || latest_ > done; });
      if (stop_) return;
      done = latest_;
      if (done == slow_period_) cv_.wait(l, [&] { return released_; });
      l.unlock();
      barrier_.mark_reply(id_, done);
    }
  }
  LockstepBarrier& barrier_;
  int id_;
  std::int64_t slow_period_;
  std::mutex m_;
  std::condition_variable cv_;
  std::int64_t latest_ = -1;
  bool stop_ = false;
  bool released_ = false;
  std::thread thread_;
};

TEST(ControlLoop, LockstepWritesInOrderWaitsForRepliesAndCountsMisses) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("lockstep"), kMs, wall);
  OutputSchedule schedule;
  const int camera = schedule.add_device("camera", 25 * kMs, 0, 0);
  const int fc = schedule.add_device("fc_broadcast", 10 * kMs, 0, 100);
  LockstepBarrier barrier;
  const int a = barrier.add_participant("mav1");
  const int b = barrier.add_participant("mav2");
  FakeAutonomy mav1(barrier, a, -1);
  FakeAutonomy mav2(barrier, b, 3);  // slow in period 3
  // A timeout far beyond a reply's time on a loaded machine: only the slow period misses.
  ControlLoop loop(clock, schedule, &barrier, {20 * kMs, 2s});
  std::int64_t physics_steps = 0;
  std::int64_t last_stamp = -1;
  int camera_frames = 0;
  loop.step_physics = [&] { ++physics_steps; };
  std::int64_t period = 0;
  loop.emit = [&](const DueOutput& o) {
    EXPECT_EQ(clock.now_ns(), o.stamp_ns) << "written when simulated time reaches its stamp";
    EXPECT_GE(o.stamp_ns, last_stamp);
    last_stamp = o.stamp_ns;
    if (o.device == camera) ++camera_frames;
    if (o.device == fc && o.stamp_ns == (period + 1) * 20 * kMs) {
      mav1.broadcast(period);
      mav2.broadcast(period);
    }
  };
  for (period = 0; period < 10; ++period) {
    const PeriodReport r = loop.run_period();
    EXPECT_EQ(clock.now_ns(), (period + 1) * 20 * kMs);
    if (period == 3) {
      EXPECT_FALSE(r.wait.all_replied);
      ASSERT_EQ(r.wait.missed.size(), 1u);
      EXPECT_EQ(r.wait.missed[0], b);
      mav2.release();  // its late reply arrives during the next period
    } else {
      EXPECT_TRUE(r.wait.all_replied) << "period " << period;
    }
  }
  EXPECT_EQ(physics_steps, 200);
  EXPECT_EQ(camera_frames, 8);
  EXPECT_EQ(barrier.stats()[b].missed_deadlines, 1);
  EXPECT_EQ(barrier.stats()[a].missed_deadlines, 0);
  EXPECT_EQ(wall.sleeps(), 0) << "lockstep never paces";
}

TEST(ControlLoop, RealtimeMeasuresOutputJitterOnTheWallClock) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("realtime"), kMs, wall);
  OutputSchedule schedule;
  const int fc = schedule.add_device("fc_broadcast", 10 * kMs, 0, 100);
  ControlLoop loop(clock, schedule, nullptr, {20 * kMs, 200ms});
  std::int64_t steps = 0;
  // Each step takes a tenth of a step of work, except step 508 that takes 8 ms.
  loop.step_physics = [&] { wall.advance_ns(++steps == 508 ? 8 * kMs : kMs / 10); };
  for (int i = 0; i < 50; ++i) loop.run_period();
  const JitterStats s = loop.jitter().report(fc);
  EXPECT_EQ(s.outputs, 100);
  EXPECT_EQ(s.p50_ns, 0.0);
  // Step 508 starts at wall 507 ms and ends at 515; two 0.1 ms steps later the
  // output stamped 510 ms leaves at 515.2 ms: its period is 15.2 ms, the next
  // (back on schedule at 520 ms) 4.8 ms; both are 5.2 ms off. All others are exact.
  EXPECT_NEAR(s.max_ns, 5.2 * kMs, 1000.0);
  EXPECT_NEAR(s.p99_ns, 5.2 * kMs, 1000.0);
  EXPECT_NEAR(s.mean_period_ns, 10.0 * kMs, 0.01 * kMs);
}

TEST(ControlLoop, RealtimeOnTheSteadyClockKeepsPeriods) {
  SteadyWallClock wall;
  SimClock clock(ClockMode::parse("realtime"), kMs, wall);
  OutputSchedule schedule;
  const int fc = schedule.add_device("fc_broadcast", 10 * kMs, 0, 100);
  ControlLoop loop(clock, schedule, nullptr, {20 * kMs, 200ms});
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 10; ++i) loop.run_period();  // 200 ms
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 195ms);
  const JitterStats s = loop.jitter().report(fc);
  EXPECT_EQ(s.outputs, 20);
  EXPECT_NEAR(s.mean_period_ns, 10.0 * kMs, 2.0 * kMs);  // loose: a shared, loaded machine
}

TEST(ControlLoop, PeriodMustBeAMultipleOfTheStep) {
  ManualWallClock wall;
  SimClock clock(ClockMode::parse("lockstep"), 3 * kMs, wall);
  OutputSchedule schedule;
  EXPECT_THROW(ControlLoop(clock, schedule, nullptr, {20 * kMs, 200ms}), std::invalid_argument);
}

}  // namespace
}  // namespace rig::clock
