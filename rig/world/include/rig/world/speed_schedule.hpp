#pragma once
// The landing vehicle's speed over time: piecewise-constant targets that begin
// at given times, reached by ramps at a bounded acceleration (a step change
// would throw a parked MAV off the platform). Distance is integrated exactly.

#include <cstddef>
#include <vector>

namespace rig::world {

class SpeedSchedule {
 public:
  //! `start_times_s` ascending, the first 0; one speed per interval; throws
  //! std::invalid_argument otherwise.
  SpeedSchedule(std::vector<double> start_times_s, std::vector<double> speeds_m_s,
                double acceleration_limit_m_s2);

  //! Speed [m/s] at time `t_s` (>= 0).
  double speed_m_s(double t_s) const;
  //! Distance [m] driven from 0 to `t_s`.
  double distance_m(double t_s) const;
  //! The scheduled (target) speed of the interval containing `t_s` [m/s].
  double target_m_s(double t_s) const;

 private:
  std::size_t interval(double t_s) const;
  double ramp_speed(std::size_t i, double tau_s) const;
  double ramp_distance(std::size_t i, double tau_s) const;

  std::vector<double> times_;
  std::vector<double> entry_;           // speed at the start of each interval
  std::vector<double> start_distance_;  // distance at the start of each interval
  std::vector<double> speeds_;
  double accel_;
};

}  // namespace rig::world
