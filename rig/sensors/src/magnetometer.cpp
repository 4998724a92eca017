#include "rig/sensors/magnetometer.hpp"

#include <cmath>

namespace rig::sensors {

MagnetometerParams MagnetometerParams::load(const firmware_bridge::params::ParameterNode& n) {
  MagnetometerParams p;
  const auto f = n.numbers("field_ned_gauss", 3);
  p.field_ned_gauss = Eigen::Vector3d(f[0], f[1], f[2]);
  p.noise_density_gauss_sqrt_hz = n.number("noise_density_gauss_sqrt_hz", 0.0, 1.0);
  p.hard_iron_sigma_gauss = n.number("hard_iron_sigma_gauss", 0.0, 1.0);
  p.disturbance_threshold = n.number("disturbance_threshold", 0.01, 10.0);
  return p;
}

MagnetometerModel::MagnetometerModel(const MagnetometerParams& p, std::uint64_t seed)
    : p_(p), rng_(seed) {
  for (int i = 0; i < 3; ++i) hard_iron_gauss_[i] = p.hard_iron_sigma_gauss * normal_(rng_);
}

MagnetometerSample MagnetometerModel::step(double dt_s, const Eigen::Quaterniond& q_world_body) {
  const double sigma = p_.noise_density_gauss_sqrt_hz / std::sqrt(dt_s);
  MagnetometerSample s;
  s.field_body_gauss = q_world_body.conjugate() * p_.field_ned_gauss + hard_iron_gauss_ +
                       disturbance_body_gauss_ +
                       sigma * Eigen::Vector3d(normal_(rng_), normal_(rng_), normal_(rng_));
  const double reference = p_.field_ned_gauss.norm();
  s.disturbance_detected =
      std::abs(s.field_body_gauss.norm() - reference) > p_.disturbance_threshold * reference;
  s.disturbance_active = !disturbance_body_gauss_.isZero();
  return s;
}

}  // namespace rig::sensors
