#include "rig/sensors/imu.hpp"

#include <cmath>

namespace rig::sensors {

using firmware_bridge::params::ParameterNode;

ImuAxisParams ImuAxisParams::load(const ParameterNode& n) {
  ImuAxisParams p;
  p.noise_density = n.number("noise_density", 0.0, 10.0);
  p.bias_random_walk = n.number("bias_random_walk", 0.0, 10.0);
  p.bias_correlation_time_s = n.number("bias_correlation_time_s", 1.0, 1e7);
  p.turn_on_bias_sigma = n.number("turn_on_bias_sigma", 0.0, 10.0);
  return p;
}

ImuParams ImuParams::load(const ParameterNode& n) {
  return {ImuAxisParams::load(n.child("gyro")), ImuAxisParams::load(n.child("accelerometer"))};
}

ImuTriadError::ImuTriadError(const ImuAxisParams& p, std::mt19937_64& rng)
    : p_(p),
      drift_{GaussMarkov::from_random_walk(p.bias_random_walk, p.bias_correlation_time_s),
             GaussMarkov::from_random_walk(p.bias_random_walk, p.bias_correlation_time_s),
             GaussMarkov::from_random_walk(p.bias_random_walk, p.bias_correlation_time_s)} {
  for (int i = 0; i < 3; ++i) turn_on_[i] = p.turn_on_bias_sigma * normal_(rng);
}

Eigen::Vector3d ImuTriadError::step(double dt_s, std::mt19937_64& rng) {
  // Discrete white noise of a density N sampled at 1/dt has sigma N / sqrt(dt).
  const double white_sigma = p_.noise_density / std::sqrt(dt_s);
  Eigen::Vector3d e;
  for (int i = 0; i < 3; ++i) {
    drift_[i].step(dt_s, normal_(rng));
    e[i] = turn_on_[i] + drift_[i].value() + white_sigma * normal_(rng);
  }
  return e;
}

Eigen::Vector3d ImuTriadError::bias() const {
  return turn_on_ + Eigen::Vector3d(drift_[0].value(), drift_[1].value(), drift_[2].value());
}

ImuModel::ImuModel(const ImuParams& p, std::uint64_t seed)
    : rng_(seed), gyro_(p.gyro, rng_), accel_(p.accelerometer, rng_) {}

ImuSample ImuModel::step(double dt_s, const Eigen::Vector3d& omega_body_rad_s,
                         const Eigen::Vector3d& specific_force_body_m_s2) {
  ImuSample s;
  s.omega_body_rad_s = omega_body_rad_s + gyro_.step(dt_s, rng_);
  s.specific_force_body_m_s2 = specific_force_body_m_s2 + accel_.step(dt_s, rng_);
  return s;
}

}  // namespace rig::sensors
