#pragma once
// Shared helpers of the renderer tests: model paths and small geometry.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "rig/render/camera_config.hpp"

namespace rig::render::test {

inline std::filesystem::path models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(source ? source : ".") / "models";
}

inline std::filesystem::path camera_file(const std::string& name) {
  return models_dir() / "cameras" / (name + ".yaml");
}

inline const char* const kCameraNames[] = {"landing_bottom", "landing_front", "picking_colour"};

}  // namespace rig::render::test
