#pragma once
// Paths of the repository's camera files for the tests.
#include <cstdlib>
#include <filesystem>
#include <string>

namespace firmware_bridge::camera_model::test {

inline std::filesystem::path models_dir() {
  const char* source = std::getenv("HILRIG_SOURCE_DIR");
  return std::filesystem::path(source ? source : HILRIG_TEST_SOURCE_DIR) / "models";
}

inline std::filesystem::path camera_file(const std::string& name) {
  return models_dir() / "cameras" / (name + ".yaml");
}

inline const char* const kCameraNames[] = {"landing_bottom", "landing_front", "picking_colour"};

}  // namespace firmware_bridge::camera_model::test
