#pragma once
// The MAV of the missions' closed-loop tests: a point mass whose attitude follows the
// MPC's command with the identified first-order response of a DJI-interfaced MAV, and
// the flight controller's state around it.
#include <array>
#include <cmath>

#include "autonomy/missions/mission_io.hpp"
#include "autonomy/planning/mpc.hpp"

namespace autonomy::missions {

struct PointMassMav {
  std::array<double, 3> p{}, v{}, a{};
  double roll = 0, pitch = 0, yaw = 0, climb = 0;
  FcStatus status = FcStatus::standby;
  bool authority = false;
  bool armed = false;
  double tilt = 0;  // tipping on the ground (dead motor) [rad]

  void step(const planning::AttitudeCommand& c, double dt, double g) {
    // The identified first-order attitude response of a DJI-interfaced MAV
    // (shared/spec/devices.md: tau 0.25-0.27 s).
    constexpr double tau_attitude = 0.25, tau_climb = 0.3;
    roll += (c.roll_rad - roll) * dt / tau_attitude;
    pitch += (c.pitch_rad - pitch) * dt / tau_attitude;
    climb += (c.climb_rate_m_s - climb) * dt / tau_climb;
    yaw += c.yaw_rate_rad_s * dt;
    // Heading frame: pitch > 0 accelerates forward, roll > 0 to the left.
    const double ax_h = g * std::tan(pitch), ay_h = g * std::tan(roll);
    const double ax = std::cos(yaw) * ax_h - std::sin(yaw) * ay_h;
    const double ay = std::sin(yaw) * ax_h + std::cos(yaw) * ay_h;
    a = {ax, ay, (climb - v[2]) / dt};
    v[0] += ax * dt;
    v[1] += ay * dt;
    v[2] = climb;
    for (int i = 0; i < 3; ++i) p[i] += v[i] * dt;
  }
};

}  // namespace autonomy::missions
