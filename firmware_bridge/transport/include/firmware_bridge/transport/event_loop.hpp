#pragma once
// A single-threaded epoll event loop with timers, used by the rig's device
// servers and by the autonomy. Timers share one timerfd armed for the earliest
// deadline (CLOCK_MONOTONIC, nanosecond resolution), so any number of timers
// costs one descriptor, and timers with equal deadlines fire in the order they
// were added.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <queue>
#include <unordered_map>
#include <vector>

#include "firmware_bridge/transport/file_descriptor.hpp"

namespace firmware_bridge::transport {

using Clock = std::chrono::steady_clock;

class EventLoop {
 public:
  //! Called with the epoll event bits (EPOLLIN, EPOLLOUT, EPOLLHUP, EPOLLERR).
  using FdCallback = std::function<void(std::uint32_t events)>;
  using TimerCallback = std::function<void()>;
  using TimerId = std::uint64_t;

  EventLoop();
  EventLoop(const EventLoop&) = delete;
  EventLoop& operator=(const EventLoop&) = delete;

  //! Watches `fd` for `events` (EPOLLIN, EPOLLOUT ...); the loop does not own `fd`.
  void add_fd(int fd, std::uint32_t events, FdCallback callback);
  //! Changes the watched events of `fd`.
  void modify_fd(int fd, std::uint32_t events);
  //! Stops watching `fd` (safe to call from inside its callback).
  void remove_fd(int fd);
  bool watches(int fd) const { return fds_.count(fd) != 0; }

  //! Runs `callback` once after `delay`.
  TimerId add_timer(Clock::duration delay, TimerCallback callback);
  //! Runs `callback` every `period`, first after one period. Deadlines advance by
  //! whole periods from the start, so a late callback does not shift later ones.
  TimerId add_periodic_timer(Clock::duration period, TimerCallback callback);
  //! Cancels a timer; unknown or fired ids are ignored.
  void cancel_timer(TimerId id);

  //! Waits at most `max_wait` for events and dispatches them; returns how many
  //! callbacks ran.
  int run_once(Clock::duration max_wait);
  //! Dispatches until stop() is called.
  void run();
  //! Makes run() return after the current dispatch (callable from callbacks).
  void stop() { stopped_ = true; }

  //! Number of timer expirations that were dispatched after their deadline by
  //! more than one millisecond (the loop was busy or the machine loaded).
  std::uint64_t late_timer_count() const { return late_timers_; }

 private:
  struct Timer {
    Clock::time_point deadline;
    Clock::duration period;  // zero for one-shot
    TimerCallback callback;
  };
  using TimerKey = std::pair<Clock::time_point, std::uint64_t>;  // deadline, insertion order

  void arm_timerfd();
  int dispatch_timers();

  FileDescriptor epoll_;
  FileDescriptor timerfd_;
  std::unordered_map<int, std::shared_ptr<FdCallback>> fds_;
  std::map<TimerKey, TimerId> queue_;  // ordered by deadline, then by order added
  std::unordered_map<TimerId, std::pair<TimerKey, Timer>> timers_;
  std::uint64_t next_id_ = 1;
  std::uint64_t next_order_ = 0;
  std::uint64_t late_timers_ = 0;
  bool stopped_ = false;
};

}  // namespace firmware_bridge::transport
