#include "autonomy/app/fc_clock_port.hpp"

#include <algorithm>

namespace autonomy::app {

FcClockPort::FcClockPort(drivers::DjiPort& inner, std::chrono::nanoseconds hold)
    : inner_(inner), hold_(hold) {}

void FcClockPort::on_fc_time(std::chrono::nanoseconds fc_time) {
  if (!fc_time_) {
    // Continue from where the local clock was, so pending timeouts neither jump nor stall.
    offset_ = inner_.now() - fc_time;
  }
  fc_time_ = fc_time;
  local_at_fc_time_ = inner_.now();
}

void FcClockPort::wait(std::chrono::nanoseconds timeout) {
  if (!side_fds_) {
    inner_.wait(timeout);
    return;
  }
  // Local time bounds the wait: the FC clock stands still between broadcasts.
  const auto deadline = inner_.now() + timeout;
  for (;;) {
    const auto fds = side_fds_();
    const auto remaining = std::max(std::chrono::nanoseconds(0), deadline - inner_.now());
    if (!inner_.wait_also(remaining, fds)) return;  // the FC's bytes, or the time is up
    serve_side_();
    if (inner_.now() >= deadline) return;
  }
}

std::chrono::nanoseconds FcClockPort::now() const {
  if (!fc_time_) return inner_.now();
  const auto silent = inner_.now() - local_at_fc_time_;
  return *fc_time_ + offset_ + std::max(std::chrono::nanoseconds(0), silent - hold_);
}

}  // namespace autonomy::app
