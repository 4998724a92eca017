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

}  // namespace autonomy::missions
