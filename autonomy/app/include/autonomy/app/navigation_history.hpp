#pragma once
// The flight controller's recent attitudes and positions, to find the state at a
// camera frame's exposure: interpolated between broadcasts, the nearest one a
// little outside the history, nothing farther.
#include <Eigen/Geometry>
#include <deque>
#include <optional>

namespace autonomy::app {

//! The flight controller's state at one broadcast, for interpolation at a frame's stamp.
struct NavigationSample {
  double t_s = 0;                                                 //!< FC time [s]
  Eigen::Quaterniond q_ned_frd = Eigen::Quaterniond::Identity();  //!< attitude
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();            //!< field frame, z = baro [m]
};

class NavigationHistory {
 public:
  //! Keeps `history_s` of samples; a stamp up to `nearest_sample_s` outside uses its end.
  NavigationHistory(double history_s, double nearest_sample_s)
      : history_s_(history_s), nearest_sample_s_(nearest_sample_s) {}
  //! Remembers one broadcast (repeated or out-of-order stamps are ignored).
  void add(const NavigationSample& sample);
  //! The state at `t_s`, or none outside the history.
  std::optional<NavigationSample> at(double t_s) const;

 private:
  double history_s_, nearest_sample_s_;
  std::deque<NavigationSample> samples_;
};

}  // namespace autonomy::app
