#pragma once
// Shared helpers of the rig_payload tests: model files of the source tree and a
// Matrice 100 held at a pose (kinematic, so neither gravity nor rotors move it).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/vehicle/matrice100.hpp"
#include "rig/world/world.hpp"

namespace rig::payload::test {

inline std::string models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::string(source ? source : HILRIG_TEST_SOURCE_DIR) + "/models";
}

inline firmware_bridge::params::ParameterNode load_model(const std::string& relative) {
  return firmware_bridge::params::ParameterNode::load_file(std::filesystem::path(models_dir()) /
                                                           relative);
}

inline world::WorldParams physics() {
  return world::WorldParams::load_default(models_dir());
}

inline vehicle::Matrice100Params matrice100() {
  return vehicle::Matrice100Params::load_default(models_dir());
}

//! Holds `body` at `p_world_m` rolled by `roll_rad` about the world x axis.
inline void hold_pose(dBodyID body, const Eigen::Vector3d& p_world_m, double roll_rad = 0.0) {
  dBodySetKinematic(body);
  dBodySetPosition(body, p_world_m.x(), p_world_m.y(), p_world_m.z());
  const dReal q[4] = {std::cos(0.5 * roll_rad), std::sin(0.5 * roll_rad), 0, 0};
  dBodySetQuaternion(body, q);
  dBodySetLinearVel(body, 0, 0, 0);
  dBodySetAngularVel(body, 0, 0, 0);
}

}  // namespace rig::payload::test
