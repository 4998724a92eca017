#pragma once
// Rotors of a quadrotor: geometry, thrust k*w^2 and reaction torque q*w^2, the
// first-order motor lag with saturation, and the mixer that turns a total
// thrust and body torques into rotor speeds (dropping yaw first when a rotor
// would saturate: yaw authority is the weakest and the least urgent).

#include <Eigen/Core>
#include <array>

#include "rig/vehicle/matrice100_params.hpp"

namespace rig::vehicle {

//! Wrench of the rotors about the centre of mass.
struct RotorWrench {
  double thrust_n = 0.0;                                      //!< along body +z [N]
  Eigen::Vector3d torque_body_n_m = Eigen::Vector3d::Zero();  //!< [N m, body]
};

class RotorMixer {
 public:
  RotorMixer(const RotorParams& rotors, double wheelbase_m);

  //! Rotor speeds [rad/s] for a wanted wrench; thrusts clipped to [idle, max].
  std::array<double, 4> speeds_for(const RotorWrench& wanted) const;
  //! The wrench that rotor speeds produce.
  RotorWrench wrench_of(const std::array<double, 4>& omega_rad_s) const;
  //! Rotor positions in the body frame [m].
  const std::array<Eigen::Vector3d, 4>& positions_body_m() const { return positions_; }
  //! Thrust of one rotor at `omega` [N].
  double thrust_n(double omega_rad_s) const { return k_ * omega_rad_s * omega_rad_s; }
  //! Largest thrust of one rotor [N].
  double max_thrust_n() const { return thrust_n(params_.omega_max_rad_s); }
  const RotorParams& params() const { return params_; }

 private:
  std::array<double, 4> clip_to_speeds(const Eigen::Vector4d& thrusts) const;

  RotorParams params_;
  double k_;
  std::array<Eigen::Vector3d, 4> positions_;
  Eigen::Matrix4d allocation_;  // [T, tx, ty, tz] = A * rotor thrusts
  Eigen::Matrix4d allocation_inv_;
};

//! First-order lag of each motor toward its commanded speed, clipped to [0, max].
class MotorBank {
 public:
  explicit MotorBank(const RotorParams& rotors) : params_(rotors) {}
  //! Advances by `dt_s` toward `command` (exact for a constant command over the step).
  void step(const std::array<double, 4>& command_rad_s, double dt_s);
  const std::array<double, 4>& omega_rad_s() const { return omega_; }

 private:
  RotorParams params_;
  std::array<double, 4> omega_{};
};

}  // namespace rig::vehicle
