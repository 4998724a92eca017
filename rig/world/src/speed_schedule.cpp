#include "rig/world/speed_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rig::world {

SpeedSchedule::SpeedSchedule(std::vector<double> start_times_s, std::vector<double> speeds_m_s,
                             double acceleration_limit_m_s2)
    : times_(std::move(start_times_s)),
      speeds_(std::move(speeds_m_s)),
      accel_(acceleration_limit_m_s2) {
  if (times_.empty() || times_.size() != speeds_.size()) {
    throw std::invalid_argument("speed schedule: need one speed per start time, got " +
                                std::to_string(times_.size()) + " times and " +
                                std::to_string(speeds_.size()) + " speeds");
  }
  if (times_.front() != 0.0)
    throw std::invalid_argument("speed schedule: first start time must be 0");
  for (std::size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1])) {
      throw std::invalid_argument("speed schedule: start times must increase");
    }
  }
  for (double v : speeds_) {
    if (!(v >= 0.0)) throw std::invalid_argument("speed schedule: speeds must be >= 0");
  }
  if (!(accel_ > 0.0))
    throw std::invalid_argument("speed schedule: acceleration limit must be > 0");
  entry_.assign(times_.size(), speeds_[0]);
  start_distance_.assign(times_.size(), 0.0);
  for (std::size_t i = 1; i < times_.size(); ++i) {
    const double duration = times_[i] - times_[i - 1];
    entry_[i] = ramp_speed(i - 1, duration);
    start_distance_[i] = start_distance_[i - 1] + ramp_distance(i - 1, duration);
  }
}

double SpeedSchedule::target_m_s(double t_s) const {
  return speeds_[interval(t_s)];
}

std::size_t SpeedSchedule::interval(double t_s) const {
  const auto it = std::upper_bound(times_.begin(), times_.end(), t_s);
  return static_cast<std::size_t>(std::max<std::ptrdiff_t>(it - times_.begin() - 1, 0));
}

// Speed `tau` seconds into interval i: a ramp from its entry speed toward its
// target, then constant.
double SpeedSchedule::ramp_speed(std::size_t i, double tau) const {
  const double dv = speeds_[i] - entry_[i];
  if (accel_ * tau >= std::abs(dv)) return speeds_[i];
  return entry_[i] + std::copysign(accel_ * tau, dv);
}

// Distance driven in the first `tau` seconds of interval i.
double SpeedSchedule::ramp_distance(std::size_t i, double tau) const {
  const double dv = speeds_[i] - entry_[i];
  const double ramp = std::min(std::abs(dv) / accel_, tau);
  const double v_ramp_end = entry_[i] + std::copysign(accel_ * ramp, dv);
  return 0.5 * (entry_[i] + v_ramp_end) * ramp + speeds_[i] * (tau - ramp);
}

double SpeedSchedule::speed_m_s(double t_s) const {
  const std::size_t i = interval(t_s);
  return ramp_speed(i, std::max(t_s - times_[i], 0.0));
}

double SpeedSchedule::distance_m(double t_s) const {
  const std::size_t i = interval(t_s);
  return start_distance_[i] + ramp_distance(i, std::max(t_s - times_[i], 0.0));
}

}  // namespace rig::world
