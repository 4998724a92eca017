#pragma once
// What the flight controller's estimator (the N1 fusing GNSS, barometer and
// IMU) reports, as an outcome model rather than a filter: position is truth
// plus the smoothed GNSS error (atmosphere and receiver; while GNSS is stale
// the error integrates the velocity error, as dead reckoning), height above
// take-off is the barometric height since the take-off reference (with its
// drift and ground effect), velocity and attitude carry small correlated
// errors. This is what the DJI broadcast must carry, not truth.
// Parameters: models/sensors/fused_navigation.yaml.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/barometer.hpp"
#include "rig/sensors/gauss_markov.hpp"
#include "rig/sensors/gnss_error.hpp"

namespace rig::sensors {

struct FusedNavigationParams {
  double position_time_constant_s = 1.0;  //!< lag of the fused position behind GNSS [s]
  double height_time_constant_s = 0.3;    //!< lag of the fused height behind the barometer [s]
  double velocity_sigma_m_s = 0.1;        //!< velocity error per axis, stationary sigma [m/s]
  double velocity_time_s = 2.0;           //!< velocity error correlation time [s]
  double attitude_sigma_rad = 0.0087;     //!< attitude error per axis, stationary sigma [rad]
  double attitude_time_s = 10.0;          //!< attitude error correlation time [s]
  int satellites_for_health_1 = 6;        //!< fewest satellites for GPS health 1
  int satellites_for_health_5 = 10;       //!< satellites for GPS health 5 (best)
  static FusedNavigationParams load(const firmware_bridge::params::ParameterNode& node);
};

//! The true state the estimate is of.
struct NavigationTruth {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();    //!< position from the arena origin [m]
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();  //!< velocity [m/s]
  Eigen::Quaterniond q_ned_body = Eigen::Quaterniond::Identity();  //!< attitude, body to NED
};

//! The flight controller's estimate.
struct FusedNavigation {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();               //!< fused position [m]
  Eigen::Vector3d v_ned_m_s = Eigen::Vector3d::Zero();             //!< fused velocity [m/s]
  Eigen::Quaterniond q_ned_body = Eigen::Quaterniond::Identity();  //!< fused attitude
  double altitude_m = 0.0;              //!< barometric altitude (ISA) [m]
  double height_above_takeoff_m = 0.0;  //!< barometric height since the take-off reference [m]
  bool gnss_valid = false;              //!< a GNSS fix within the last epochs
  int gps_health = 0;                   //!< 0 (none) .. 5 (best), as the DJI broadcast has it
};

class FusedNavigationModel {
 public:
  FusedNavigationModel(const FusedNavigationParams& p, std::uint64_t seed);
  //! Advances by `dt_s`. `gnss` is the receiver's new epoch if one arrived in this
  //! step; `baro` the barometer's sample of this step.
  FusedNavigation step(double dt_s, const NavigationTruth& truth,
                       const std::optional<GnssMeasurement>& gnss, const BarometerSample& baro);
  //! Latches the take-off height reference at the current fused barometric
  //! altitude (the N1 does this when the motors start).
  void latch_takeoff_reference() { takeoff_altitude_m_ = altitude_m_; }
  //! GPS health for a satellite count.
  int gps_health(int satellites) const;

 private:
  FusedNavigationParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<GaussMarkov, 3> velocity_error_;
  std::array<GaussMarkov, 3> attitude_error_;
  Eigen::Vector3d position_error_m_ = Eigen::Vector3d::Zero();
  bool have_position_error_ = false;
  std::optional<double> altitude_m_;
  std::optional<double> takeoff_altitude_m_;
  double since_gnss_s_ = 0.0;
  int last_health_ = 0;
  bool gnss_valid_ = false;
};

}  // namespace rig::sensors
