#include "firmware_bridge/transport/event_loop.hpp"

#include <gtest/gtest.h>
#include <sys/epoll.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

namespace firmware_bridge::transport {
namespace {

using namespace std::chrono_literals;

void run_until(EventLoop& loop, const std::function<bool()>& done, Clock::duration limit = 5s) {
  const auto end = Clock::now() + limit;
  while (!done() && Clock::now() < end) loop.run_once(10ms);
}

TEST(EventLoop, TimersFireInDeadlineOrderNeverEarly) {
  EventLoop loop;
  const std::vector<int> delays_ms{30, 5, 20, 5, 1, 12, 40, 2};
  struct Firing {
    int index;
    Clock::duration lateness;
  };
  std::vector<Firing> fired;
  for (int i = 0; i < static_cast<int>(delays_ms.size()); ++i) {
    const auto delay = std::chrono::milliseconds(delays_ms[static_cast<std::size_t>(i)]);
    // The loop reads the clock after this, so its deadline is at or after ours.
    const auto deadline = Clock::now() + delay;
    loop.add_timer(delay, [&fired, i, deadline] { fired.push_back({i, Clock::now() - deadline}); });
  }
  run_until(loop, [&] { return fired.size() == delays_ms.size(); });
  ASSERT_EQ(fired.size(), delays_ms.size());
  // Order by deadline; equal deadlines (the two 5 ms timers) in the order added.
  const std::vector<int> expected{4, 7, 1, 3, 5, 2, 0, 6};
  for (std::size_t k = 0; k < fired.size(); ++k) {
    EXPECT_EQ(fired[k].index, expected[k]) << "position " << k;
    EXPECT_GE(fired[k].lateness, 0ns) << "timer " << fired[k].index << " fired early";
  }
  // timerfd has nanosecond resolution; the bound is the scheduling noise of a
  // loaded 2-core CI machine (several compilers running beside the tests).
  std::vector<Clock::duration> lateness;
  for (const auto& f : fired) lateness.push_back(f.lateness);
  std::sort(lateness.begin(), lateness.end());
  EXPECT_LT(lateness[lateness.size() / 2], 25ms);
}

TEST(EventLoop, PeriodicTimerKeepsItsCadence) {
  EventLoop loop;
  std::vector<Clock::time_point> ticks;
  const auto start = Clock::now();
  loop.add_periodic_timer(10ms, [&] { ticks.push_back(Clock::now()); });
  run_until(loop, [&] { return ticks.size() >= 20; });
  ASSERT_GE(ticks.size(), 20u);
  // Deadlines are start + k * period, so the 20th tick is not late by the sum of jitters.
  const auto twentieth = ticks[19] - start;
  EXPECT_GE(twentieth, 200ms);
  EXPECT_LT(twentieth, 260ms);
}

TEST(EventLoop, CancelledTimersDoNotFire) {
  EventLoop loop;
  int fired = 0;
  const auto id = loop.add_timer(5ms, [&] { ++fired; });
  loop.add_timer(1ms, [&] { loop.cancel_timer(id); });
  bool done = false;
  loop.add_timer(20ms, [&] { done = true; });
  run_until(loop, [&] { return done; });
  EXPECT_EQ(fired, 0);
}

TEST(EventLoop, PeriodicTimerMayCancelItself) {
  EventLoop loop;
  int count = 0;
  EventLoop::TimerId id = 0;
  id = loop.add_periodic_timer(1ms, [&] {
    if (++count == 3) loop.cancel_timer(id);
  });
  bool done = false;
  loop.add_timer(30ms, [&] { done = true; });
  run_until(loop, [&] { return done; });
  EXPECT_EQ(count, 3);
}

TEST(EventLoop, FileDescriptorCallbacksAndStop) {
  EventLoop loop;
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  std::string received;
  loop.add_fd(pipe_fds[0], EPOLLIN, [&](std::uint32_t) {
    char buffer[16];
    const auto n = ::read(pipe_fds[0], buffer, sizeof buffer);
    received.append(buffer, static_cast<std::size_t>(n));
    if (received == "hello") loop.stop();
  });
  loop.add_timer(2ms, [&] { ASSERT_EQ(::write(pipe_fds[1], "hello", 5), 5); });
  loop.add_timer(2s, [&] { loop.stop(); });  // a safety net, not the expected path
  loop.run();
  EXPECT_EQ(received, "hello");
  loop.remove_fd(pipe_fds[0]);
  EXPECT_FALSE(loop.watches(pipe_fds[0]));
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
}

TEST(EventLoop, RejectsNonPositivePeriod) {
  EventLoop loop;
  EXPECT_THROW(loop.add_periodic_timer(0ns, [] {}), std::invalid_argument);
}

}  // namespace
}  // namespace firmware_bridge::transport
