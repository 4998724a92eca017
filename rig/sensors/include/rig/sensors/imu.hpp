#pragma once
// IMU (gyroscope and accelerometer): white noise from a noise density, a bias
// that is a Gauss-Markov process driven by the bias random walk, and a
// turn-on bias drawn once. ADIS16448-class defaults: models/sensors/imu_adis16448.yaml.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/sensors/gauss_markov.hpp"

namespace rig::sensors {

//! Error parameters of one triad (gyro or accelerometer).
struct ImuAxisParams {
  double noise_density = 0.0;               //!< white noise density [unit/sqrt(Hz)]
  double bias_random_walk = 0.0;            //!< bias random-walk density [unit/s/sqrt(Hz)]
  double bias_correlation_time_s = 1000.0;  //!< bias correlation time [s]
  double turn_on_bias_sigma = 0.0;          //!< sigma of the constant bias drawn at start [unit]
  static ImuAxisParams load(const firmware_bridge::params::ParameterNode& node);
};

struct ImuParams {
  ImuAxisParams gyro;           //!< [rad/s] based
  ImuAxisParams accelerometer;  //!< [m/s^2] based
  static ImuParams load(const firmware_bridge::params::ParameterNode& node);
};

struct ImuSample {
  Eigen::Vector3d omega_body_rad_s = Eigen::Vector3d::Zero();          //!< measured rate [rad/s]
  Eigen::Vector3d specific_force_body_m_s2 = Eigen::Vector3d::Zero();  //!< measured [m/s^2]
};

//! Errors of one triad.
class ImuTriadError {
 public:
  ImuTriadError(const ImuAxisParams& p, std::mt19937_64& rng);
  //! Advances by `dt_s` and returns the total error to add to truth.
  Eigen::Vector3d step(double dt_s, std::mt19937_64& rng);
  //! Current bias (turn-on + drifting) [unit].
  Eigen::Vector3d bias() const;

 private:
  ImuAxisParams p_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::array<GaussMarkov, 3> drift_;
  Eigen::Vector3d turn_on_ = Eigen::Vector3d::Zero();
};

class ImuModel {
 public:
  ImuModel(const ImuParams& p, std::uint64_t seed);
  //! Advances by `dt_s` [s] and measures the true rate and specific force.
  ImuSample step(double dt_s, const Eigen::Vector3d& omega_body_rad_s,
                 const Eigen::Vector3d& specific_force_body_m_s2);
  const ImuTriadError& gyro() const { return gyro_; }
  const ImuTriadError& accelerometer() const { return accel_; }

 private:
  std::mt19937_64 rng_;
  ImuTriadError gyro_;
  ImuTriadError accel_;
};

}  // namespace rig::sensors
