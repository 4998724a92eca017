#include "rig/vehicle/rotor_mixer.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace rig::vehicle {

RotorMixer::RotorMixer(const RotorParams& rotors, double wheelbase_m)
    : params_(rotors), k_(rotors.thrust_coefficient) {
  const double arm = 0.5 * wheelbase_m;
  const double q_over_k = params_.torque_coefficient / params_.thrust_coefficient;
  for (std::size_t i = 0; i < 4; ++i) {
    const double a = params_.arm_angles_rad[i];
    positions_[i] = {arm * std::cos(a), arm * std::sin(a), params_.height_m};
    // Thrust along +z at r: torque r x F = (y F, -x F, 0); the reaction torque
    // opposes the spin.
    allocation_.col(static_cast<Eigen::Index>(i)) << 1.0, positions_[i].y(), -positions_[i].x(),
        -params_.spin_directions[i] * q_over_k;
  }
  allocation_inv_ = allocation_.inverse();
}

std::array<double, 4> RotorMixer::clip_to_speeds(const Eigen::Vector4d& thrusts) const {
  std::array<double, 4> omega{};
  const double t_min = thrust_n(params_.omega_idle_rad_s);
  const double t_max = max_thrust_n();
  for (std::size_t i = 0; i < 4; ++i) {
    const double t = std::clamp(thrusts[static_cast<Eigen::Index>(i)], t_min, t_max);
    omega[i] = std::sqrt(t / k_);
  }
  return omega;
}

std::array<double, 4> RotorMixer::speeds_for(const RotorWrench& wanted) const {
  const Eigen::Vector4d base =
      allocation_inv_ *
      Eigen::Vector4d(wanted.thrust_n, wanted.torque_body_n_m.x(), wanted.torque_body_n_m.y(), 0.0);
  const Eigen::Vector4d yaw =
      allocation_inv_ * Eigen::Vector4d(0.0, 0.0, 0.0, wanted.torque_body_n_m.z());
  // Largest share s in [0, 1] of the yaw torque that keeps every rotor in range.
  const double t_min = thrust_n(params_.omega_idle_rad_s);
  const double t_max = max_thrust_n();
  double s = 1.0;
  for (Eigen::Index i = 0; i < 4; ++i) {
    const double b = std::clamp(base[i], t_min, t_max);
    if (yaw[i] > 0.0) s = std::min(s, (t_max - b) / yaw[i]);
    if (yaw[i] < 0.0) s = std::min(s, (t_min - b) / yaw[i]);
  }
  return clip_to_speeds(base + std::max(s, 0.0) * yaw);
}

RotorWrench RotorMixer::wrench_of(const std::array<double, 4>& omega_rad_s) const {
  Eigen::Vector4d t;
  for (std::size_t i = 0; i < 4; ++i) t[static_cast<Eigen::Index>(i)] = thrust_n(omega_rad_s[i]);
  const Eigen::Vector4d w = allocation_ * t;
  return {w[0], {w[1], w[2], w[3]}};
}

void MotorBank::step(const std::array<double, 4>& command_rad_s, double dt_s) {
  const double a = 1.0 - std::exp(-dt_s / params_.time_constant_s);
  for (std::size_t i = 0; i < 4; ++i) {
    const double c = std::clamp(command_rad_s[i], 0.0, params_.omega_max_rad_s);
    omega_[i] += a * (c - omega_[i]);
  }
}

}  // namespace rig::vehicle
