#include "rig/clock/sim_clock.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rig::clock {

SimClock::SimClock(ClockMode mode, std::int64_t step_ns, WallClock& wall)
    : mode_(mode), step_ns_(step_ns), wall_(wall) {
  if (step_ns_ <= 0) throw std::invalid_argument("sim clock: step must be > 0 ns");
  restart_pacing();
}

void SimClock::restart_pacing() {
  origin_wall_ns_ = wall_.now_ns();
  origin_sim_ns_ = now_ns();
}

std::int64_t SimClock::advance() {
  ++steps_;
  if (!mode_.paced()) return now_ns();
  const double wall_offset = static_cast<double>(now_ns() - origin_sim_ns_) / mode_.scale;
  const std::int64_t due = origin_wall_ns_ + static_cast<std::int64_t>(std::llround(wall_offset));
  const std::int64_t wall_now = wall_.now_ns();
  const std::int64_t lag = wall_now - due;
  max_lag_ns_ = std::max(max_lag_ns_, lag);
  if (static_cast<double>(lag) > static_cast<double>(step_ns_) / mode_.scale) ++overruns_;
  if (lag < 0) wall_.sleep_until_ns(due);
  return now_ns();
}

}  // namespace rig::clock
