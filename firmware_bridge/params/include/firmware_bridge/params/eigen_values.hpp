#pragma once
// Parameter values as Eigen vectors, for the modules that do geometry (they link
// Eigen themselves; the parameter reader does not need it).

#include <Eigen/Core>
#include <string>

#include "firmware_bridge/params/parameter_file.hpp"

namespace firmware_bridge::params {

//! `key` as exactly three numbers; throws ParameterError naming file and line otherwise.
inline Eigen::Vector3d vector3(const ParameterNode& node, const std::string& key) {
  const auto v = node.numbers(key, 3);
  return {v[0], v[1], v[2]};
}

}  // namespace firmware_bridge::params
