#include "firmware_bridge/transport/event_loop.hpp"

#include <sys/epoll.h>
#include <sys/timerfd.h>
#include <unistd.h>

#include <array>
#include <cerrno>

namespace firmware_bridge::transport {

EventLoop::EventLoop()
    : epoll_(::epoll_create1(EPOLL_CLOEXEC)),
      timerfd_(::timerfd_create(CLOCK_MONOTONIC, TFD_NONBLOCK | TFD_CLOEXEC)) {
  if (!epoll_) throw errno_error("epoll_create1");
  if (!timerfd_) throw errno_error("timerfd_create");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = timerfd_.get();
  if (::epoll_ctl(epoll_.get(), EPOLL_CTL_ADD, timerfd_.get(), &ev) < 0) {
    throw errno_error("epoll_ctl(timerfd)");
  }
}

void EventLoop::add_fd(int fd, std::uint32_t events, FdCallback callback) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_.get(), EPOLL_CTL_ADD, fd, &ev) < 0) {
    throw errno_error("epoll_ctl(ADD fd " + std::to_string(fd) + ")");
  }
  fds_[fd] = std::make_shared<FdCallback>(std::move(callback));
}

void EventLoop::modify_fd(int fd, std::uint32_t events) {
  epoll_event ev{};
  ev.events = events;
  ev.data.fd = fd;
  if (::epoll_ctl(epoll_.get(), EPOLL_CTL_MOD, fd, &ev) < 0) {
    throw errno_error("epoll_ctl(MOD fd " + std::to_string(fd) + ")");
  }
}

void EventLoop::remove_fd(int fd) {
  if (fds_.erase(fd) == 0) return;
  // The descriptor may already be closed; EBADF/ENOENT then mean "not watched".
  ::epoll_ctl(epoll_.get(), EPOLL_CTL_DEL, fd, nullptr);
}

EventLoop::TimerId EventLoop::add_timer(Clock::duration delay, TimerCallback callback) {
  const TimerId id = next_id_++;
  const TimerKey key{Clock::now() + delay, next_order_++};
  timers_[id] = {key, Timer{key.first, Clock::duration::zero(), std::move(callback)}};
  queue_[key] = id;
  arm_timerfd();
  return id;
}

EventLoop::TimerId EventLoop::add_periodic_timer(Clock::duration period, TimerCallback callback) {
  if (period <= Clock::duration::zero()) {
    throw std::invalid_argument("add_periodic_timer: period must be positive");
  }
  const TimerId id = add_timer(period, std::move(callback));
  timers_[id].second.period = period;
  return id;
}

void EventLoop::cancel_timer(TimerId id) {
  const auto it = timers_.find(id);
  if (it == timers_.end()) return;
  queue_.erase(it->second.first);
  timers_.erase(it);
  arm_timerfd();
}

void EventLoop::arm_timerfd() {
  itimerspec spec{};
  if (!queue_.empty()) {
    const auto deadline = queue_.begin()->first.first.time_since_epoch();
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline).count();
    // An all-zero it_value disarms the timer, so a deadline at 0 becomes 1 ns.
    spec.it_value.tv_sec = ns / 1'000'000'000;
    spec.it_value.tv_nsec = ns % 1'000'000'000;
    if (spec.it_value.tv_sec == 0 && spec.it_value.tv_nsec == 0) spec.it_value.tv_nsec = 1;
  }
  // steady_clock on Linux is CLOCK_MONOTONIC, so absolute deadlines carry over.
  if (::timerfd_settime(timerfd_.get(), TFD_TIMER_ABSTIME, &spec, nullptr) < 0) {
    throw errno_error("timerfd_settime");
  }
}

int EventLoop::dispatch_timers() {
  std::uint64_t expirations = 0;
  while (::read(timerfd_.get(), &expirations, sizeof expirations) > 0) {
  }
  int ran = 0;
  const auto now = Clock::now();
  // Only timers due now run; ones a callback adds for "now" wait for the next turn.
  while (!queue_.empty() && queue_.begin()->first.first <= now && !stopped_) {
    const auto [key, id] = *queue_.begin();
    queue_.erase(queue_.begin());
    auto& entry = timers_.at(id);
    Timer& timer = entry.second;
    if (now - timer.deadline > std::chrono::milliseconds(1)) ++late_timers_;
    TimerCallback callback = timer.callback;  // the callback may cancel its own timer
    if (timer.period > Clock::duration::zero()) {
      timer.deadline += timer.period;
      const TimerKey next{timer.deadline, next_order_++};
      entry.first = next;
      queue_[next] = id;
    } else {
      timers_.erase(id);
    }
    callback();
    ++ran;
  }
  arm_timerfd();
  return ran;
}

int EventLoop::run_once(Clock::duration max_wait) {
  std::array<epoll_event, 64> events{};
  const auto ms = std::chrono::ceil<std::chrono::milliseconds>(max_wait).count();
  const int n = ::epoll_wait(epoll_.get(), events.data(), static_cast<int>(events.size()),
                             static_cast<int>(ms < 0 ? 0 : ms));
  if (n < 0) {
    if (errno == EINTR) return 0;
    throw errno_error("epoll_wait");
  }
  int ran = 0;
  for (int i = 0; i < n; ++i) {
    const int fd = events[static_cast<std::size_t>(i)].data.fd;
    if (fd == timerfd_.get()) {
      ran += dispatch_timers();
      continue;
    }
    const auto it = fds_.find(fd);
    if (it == fds_.end()) continue;    // removed by an earlier callback in this batch
    const auto callback = it->second;  // keeps the callback alive if it removes itself
    (*callback)(events[static_cast<std::size_t>(i)].events);
    ++ran;
  }
  return ran;
}

void EventLoop::run() {
  stopped_ = false;
  while (!stopped_) run_once(std::chrono::seconds(1));
}

}  // namespace firmware_bridge::transport
