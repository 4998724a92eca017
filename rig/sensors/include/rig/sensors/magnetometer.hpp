#pragma once
// Magnetometer: the Earth's field rotated into the body, a hard-iron bias,
// white noise, and a disturbance field (e.g. the gripper's electromagnet or
// extra shielding) that the flight controller detects as an inconsistent field
// and answers with its compass failsafe. Parameters: models/sensors/magnetometer.yaml.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>

#include "firmware_bridge/params/parameter_file.hpp"

namespace rig::sensors {

struct MagnetometerParams {
  Eigen::Vector3d field_ned_gauss{0.33, 0.01, 0.27};  //!< Earth's field at the arena [G]
  double noise_density_gauss_sqrt_hz = 1e-3;          //!< white noise density [G/sqrt(Hz)]
  double hard_iron_sigma_gauss = 0.01;                //!< sigma of the constant bias per axis [G]
  double disturbance_threshold = 0.15;  //!< relative magnitude error taken as a disturbance
  static MagnetometerParams load(const firmware_bridge::params::ParameterNode& node);
};

struct MagnetometerSample {
  Eigen::Vector3d field_body_gauss = Eigen::Vector3d::Zero();  //!< measured field [G]
  //! The measured magnitude departs from the Earth's by more than the threshold:
  //! what the flight controller sees as a compass error.
  bool disturbance_detected = false;
  bool disturbance_active = false;  //!< truth: a disturbance field is applied
};

class MagnetometerModel {
 public:
  MagnetometerModel(const MagnetometerParams& p, std::uint64_t seed);
  //! Advances by `dt_s` and measures at attitude `q_world_body` (body to NED).
  MagnetometerSample step(double dt_s, const Eigen::Quaterniond& q_world_body);
  //! Fault hook: an extra field in the body frame [G]; zero to clear.
  void set_disturbance_body_gauss(const Eigen::Vector3d& d) { disturbance_body_gauss_ = d; }
  const Eigen::Vector3d& hard_iron_gauss() const { return hard_iron_gauss_; }

 private:
  MagnetometerParams p_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d hard_iron_gauss_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d disturbance_body_gauss_ = Eigen::Vector3d::Zero();
};

}  // namespace rig::sensors
