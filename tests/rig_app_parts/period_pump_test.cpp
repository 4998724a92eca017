// The period pump with a fake world and fake autonomies: the order of the
// calls in a period, replies and missed deadlines in lockstep, pacing on the
// wall clock, and the shutdown loop.
#include "rig/app/period_pump.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace {

using namespace std::chrono_literals;
using rig::app::PeriodPump;
using rig::app::PumpTiming;

struct FakeWorld final : rig::app::PeriodWorld {
  std::int64_t steps = 0;
  std::vector<std::string> calls;
  void step() override { ++steps; }
  std::int64_t now_ns() const override { return steps * 1'000'000; }
  void write_outputs(std::int64_t t) override { calls.push_back("write " + std::to_string(t)); }
  void settle(std::int64_t t, std::chrono::nanoseconds) override {
    calls.push_back("settle " + std::to_string(t));
  }
  void receive(std::int64_t t) override { calls.push_back("receive " + std::to_string(t)); }
};

// Replies after `polls_to_reply` polls of a period; never when negative.
struct FakeAutonomy final : rig::app::ReplySource {
  std::string id = "mav1";
  bool process = true;
  bool running = true;
  int polls_to_reply = 0;
  int polls = 0;
  std::vector<std::int64_t> replies_at;
  int taken_all = 0;
  std::string name() const override { return id; }
  bool has_process() const override { return process; }
  bool take_reply(std::int64_t t) override {
    if (polls_to_reply < 0 || polls++ < polls_to_reply) return false;
    polls = 0;
    replies_at.push_back(t);
    return true;
  }
  void take_all(std::int64_t) override { ++taken_all; }
  bool alive() override { return running; }
};

TEST(PeriodPump, ALockstepPeriodStepsWritesWaitsSettlesAndReceivesInThatOrder) {
  FakeWorld world;
  FakeAutonomy mav;
  mav.polls_to_reply = 3;  // the reply comes on the fourth look
  std::atomic<bool> stop{false};
  PeriodPump pump({.lockstep = true, .steps_per_period = 20}, world, {&mav}, stop);
  EXPECT_EQ(pump.run_period(), 0);
  EXPECT_EQ(pump.run_period(), 1);
  EXPECT_EQ(world.steps, 40);
  EXPECT_EQ(world.calls,
            (std::vector<std::string>{"write 20000000", "settle 20000000", "receive 20000000",
                                      "write 40000000", "settle 40000000", "receive 40000000"}));
  EXPECT_EQ(mav.replies_at, (std::vector<std::int64_t>{20'000'000, 40'000'000}));
  EXPECT_EQ(pump.missed_deadlines(), 0);
  EXPECT_EQ(mav.taken_all, 0);  // lockstep never reads past the reply
}

TEST(PeriodPump, ASilentAutonomyMissesTheDeadlineAndTimeGoesOn) {
  FakeWorld world;
  FakeAutonomy mav;
  mav.polls_to_reply = -1;
  std::atomic<bool> stop{false};
  PeriodPump pump({.lockstep = true, .steps_per_period = 10, .reply_timeout = 5ms}, world, {&mav},
                  stop);
  pump.run_period();
  pump.run_period();
  EXPECT_EQ(world.steps, 20);
  EXPECT_EQ(pump.missed_deadlines(), 2);
  EXPECT_EQ(pump.barrier().stats()[0].name, "mav1");
}

TEST(PeriodPump, AnEndedAutonomyOrAnExternalOneDoesNotHoldThePeriodUp) {
  FakeWorld world;
  FakeAutonomy ended, external;
  ended.polls_to_reply = -1;
  ended.running = false;
  external.id = "mav2";
  external.process = false;
  std::atomic<bool> stop{false};
  PeriodPump pump({.lockstep = true, .steps_per_period = 1, .reply_timeout = 10s}, world,
                  {&ended, &external}, stop);
  const auto t0 = std::chrono::steady_clock::now();
  pump.run_period();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);  // did not wait for the timeout
  // Nothing was started for mav2: it cannot miss a deadline (mav1's process went silent).
  EXPECT_EQ(pump.barrier().stats()[1].name, "mav2");
  EXPECT_EQ(pump.barrier().stats()[1].missed_deadlines, 0);
}

TEST(PeriodPump, APacedPeriodEndsNoEarlierThanItsWallTimeAndTakesEverything) {
  FakeWorld world;
  FakeAutonomy mav;
  std::atomic<bool> stop{false};
  PeriodPump pump({.lockstep = false, .scale = 1.0, .steps_per_period = 20}, world, {&mav}, stop);
  pump.start_clock();
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 3; ++i) pump.run_period();
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 60ms);  // 3 periods of 20 ms, scale 1
  EXPECT_GE(mav.taken_all, 3);                             // at least once a period
  EXPECT_TRUE(mav.replies_at.empty());
  EXPECT_EQ(pump.missed_deadlines(), 0);
  EXPECT_EQ(world.calls.back(), "receive 60000000");  // no settle when paced
}

TEST(PeriodPump, APacedRigBehindTheWallClockSaysSo) {
  FakeWorld world;
  FakeAutonomy mav;
  std::atomic<bool> stop{false};
  PeriodPump pump({.lockstep = false, .steps_per_period = 20, .late_threshold = 1ms}, world, {&mav},
                  stop);
  pump.start_clock();
  std::this_thread::sleep_for(50ms);  // the rig stalled: 20 ms of simulated time is past
  pump.run_period();
  EXPECT_TRUE(pump.late());
}

TEST(PeriodPump, AStopEndsTheStartWaitAtOnce) {
  FakeWorld world;
  FakeAutonomy mav;
  mav.polls_to_reply = -1;
  std::atomic<bool> stop{true};
  PeriodPump pump({}, world, {&mav}, stop);
  EXPECT_FALSE(pump.wait_for_start(30s));
}

TEST(PeriodPump, ShutdownKeepsTheWorldRunningWhileAsked) {
  FakeWorld world;
  FakeAutonomy mav;
  std::atomic<bool> stop{false};
  PeriodPump pump({.steps_per_period = 20}, world, {&mav}, stop);
  int checks = 0;
  pump.run_while([&] { return ++checks <= 3; }, 10s);
  EXPECT_EQ(world.steps, 60);
  EXPECT_EQ(mav.taken_all, 3);
}

}  // namespace
