// The bounded wait with real threads as participants: prompt replies release
// the wait early, a silent participant costs exactly one missed deadline per
// period after the timeout, late and future replies are counted, not trusted.
#include "rig/clock/lockstep_barrier.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace rig::clock {
namespace {

using namespace std::chrono_literals;

TEST(LockstepBarrier, PromptRepliesReleaseTheWaitEarly) {
  LockstepBarrier b;
  const int a = b.add_participant("mav1");
  const int c = b.add_participant("mav2");
  for (std::int64_t k = 0; k < 20; ++k) {
    b.begin_period(k);
    std::thread t1([&] { b.mark_reply(a, k); });
    std::thread t2([&] {
      std::this_thread::sleep_for(1ms);
      b.mark_reply(c, k);
    });
    const WaitResult r = b.wait(5s);
    t1.join();
    t2.join();
    EXPECT_TRUE(r.all_replied);
    EXPECT_TRUE(r.missed.empty());
    EXPECT_LT(r.waited_ns, 1'000'000'000);
  }
  EXPECT_EQ(b.missed_deadlines(), 0);
  EXPECT_EQ(b.stats()[1].replies, 20);
}

TEST(LockstepBarrier, ASilentParticipantMissesAfterTheTimeout) {
  LockstepBarrier b;
  const int a = b.add_participant("mav1");
  b.add_participant("mav2");  // never replies
  for (std::int64_t k = 0; k < 3; ++k) {
    b.begin_period(k);
    b.mark_reply(a, k);
    const auto start = std::chrono::steady_clock::now();
    const WaitResult r = b.wait(30ms);
    EXPECT_GE(std::chrono::steady_clock::now() - start, 30ms);
    EXPECT_FALSE(r.all_replied);
    ASSERT_EQ(r.missed.size(), 1u);
    EXPECT_EQ(r.missed[0], 1);
  }
  EXPECT_EQ(b.stats()[1].missed_deadlines, 3);
  EXPECT_EQ(b.stats()[0].missed_deadlines, 0);
}

TEST(LockstepBarrier, LateFutureAndUnknownRepliesAreCountedNotTrusted) {
  LockstepBarrier b;
  const int a = b.add_participant("mav1");
  b.begin_period(0);
  b.wait(1ms);         // a misses period 0
  b.mark_reply(a, 0);  // arrives after its deadline: late
  b.begin_period(1);
  b.mark_reply(a, 0);  // for an old period: late
  b.mark_reply(a, 5);  // for a future period: bad
  b.mark_reply(7, 1);  // unknown participant: ignored
  const WaitResult r = b.wait(1ms);
  EXPECT_FALSE(r.all_replied);
  EXPECT_EQ(b.stats()[0].late_replies, 2);
  EXPECT_EQ(b.stats()[0].bad_replies, 1);
  EXPECT_EQ(b.stats()[0].missed_deadlines, 2);
  EXPECT_EQ(b.stats()[0].replies, 0);
}

TEST(LockstepBarrier, PeriodsMustIncrease) {
  LockstepBarrier b;
  b.begin_period(3);
  EXPECT_THROW(b.begin_period(3), std::invalid_argument);
}

}  // namespace
}  // namespace rig::clock
