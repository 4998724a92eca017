#include "rig/clock/wall_clock.hpp"

#include <chrono>
#include <thread>

namespace rig::clock {

std::int64_t SteadyWallClock::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void SteadyWallClock::sleep_until_ns(std::int64_t t_ns) {
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::nanoseconds(t_ns)));
}

std::int64_t ManualWallClock::now_ns() {
  std::lock_guard<std::mutex> lock(mutex_);
  return now_;
}

void ManualWallClock::sleep_until_ns(std::int64_t t_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (t_ns > now_) {
    now_ = t_ns + oversleep_;
    ++sleeps_;
  }
}

void ManualWallClock::advance_ns(std::int64_t dt_ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  now_ += dt_ns;
}

void ManualWallClock::set_oversleep_ns(std::int64_t ns) {
  std::lock_guard<std::mutex> lock(mutex_);
  oversleep_ = ns;
}

int ManualWallClock::sleeps() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return sleeps_;
}

}  // namespace rig::clock
