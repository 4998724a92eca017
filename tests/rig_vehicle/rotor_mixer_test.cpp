// The mixer inverts the rotor allocation (checked by recomputing the wrench from
// forces at the rotor positions), and gives up yaw before roll and pitch.
#include "rig/vehicle/rotor_mixer.hpp"

#include <gtest/gtest.h>

#include "flight_fixture.hpp"

namespace rig::vehicle {
namespace {

TEST(RotorMixer, SpeedsReproduceTheWantedWrench) {
  const Matrice100Params p = Matrice100Params::load_default(test::models_dir());
  RotorMixer mixer(p.rotors, p.airframe.wheelbase_m);
  const RotorWrench wanted{24.0, {0.3, -0.2, 0.05}};
  const auto omega = mixer.speeds_for(wanted);
  // Independent sum of r x F and reaction torques.
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  double thrust = 0.0;
  for (std::size_t i = 0; i < 4; ++i) {
    const double t = p.rotors.thrust_coefficient * omega[i] * omega[i];
    thrust += t;
    torque += mixer.positions_body_m()[i].cross(Eigen::Vector3d(0, 0, t));
    torque.z() -= p.rotors.spin_directions[i] * p.rotors.torque_coefficient * omega[i] * omega[i];
  }
  EXPECT_NEAR(thrust, wanted.thrust_n, 1e-9);
  EXPECT_NEAR((torque - wanted.torque_body_n_m).norm(), 0.0, 1e-9);
  const RotorWrench back = mixer.wrench_of(omega);
  EXPECT_NEAR(back.thrust_n, wanted.thrust_n, 1e-9);
}

TEST(RotorMixer, SaturationGivesUpYawAndKeepsRollPitch) {
  const Matrice100Params p = Matrice100Params::load_default(test::models_dir());
  RotorMixer mixer(p.rotors, p.airframe.wheelbase_m);
  const RotorWrench wanted{24.0, {0.4, 0.0, 5.0}};  // far more yaw than the rotors can give
  const RotorWrench got = mixer.wrench_of(mixer.speeds_for(wanted));
  EXPECT_NEAR(got.thrust_n, 24.0, 1e-6);
  EXPECT_NEAR(got.torque_body_n_m.x(), 0.4, 1e-6);
  EXPECT_GT(got.torque_body_n_m.z(), 0.05);
  EXPECT_LT(got.torque_body_n_m.z(), 5.0);
  for (double w : mixer.speeds_for(wanted)) {
    EXPECT_LE(w, p.rotors.omega_max_rad_s + 1e-9);
    EXPECT_GE(w, p.rotors.omega_idle_rad_s - 1e-9);
  }
}

TEST(MotorBank, FollowsAFirstOrderLagAndSaturates) {
  const Matrice100Params p = Matrice100Params::load_default(test::models_dir());
  MotorBank motors(p.rotors);
  const double tau = p.rotors.time_constant_s;
  for (int i = 0; i < static_cast<int>(tau / 0.001); ++i) motors.step({500, 500, 500, 5000}, 0.001);
  EXPECT_NEAR(motors.omega_rad_s()[0], 500.0 * (1.0 - std::exp(-1.0)), 1.0);
  for (int i = 0; i < 1000; ++i) motors.step({500, 500, 500, 5000}, 0.001);
  EXPECT_NEAR(motors.omega_rad_s()[3], p.rotors.omega_max_rad_s, 1e-6);
}

}  // namespace
}  // namespace rig::vehicle
