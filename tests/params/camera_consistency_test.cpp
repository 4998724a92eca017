// The autonomy's perception must model the same cameras the rig renders. Both
// read lens and mount from the same models/cameras/<file>.yaml
// (firmware_bridge/camera_model); what is left to agree is which file: the one
// models/autonomy/perception.yaml names for a camera must be the one
// models/cameras/roles.yaml gives the landing MAV under the same name.
#include <gtest/gtest.h>

#include <map>

#include "firmware_bridge/params/parameter_file.hpp"

namespace {

using firmware_bridge::params::ParameterNode;
const std::filesystem::path kModels = std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models";

std::map<std::string, std::string> files_by_name(const ParameterNode& list,
                                                 const std::string& file_key) {
  std::map<std::string, std::string> out;
  for (std::size_t i = 0; i < list.size(); ++i) {
    out[list.element(i).text("name")] = list.element(i).text(file_key);
  }
  return out;
}

TEST(CameraConsistency, PerceptionNamesTheCameraFilesTheLandingMavRendersWith) {
  const auto perception =
      files_by_name(ParameterNode::load_file(kModels / "autonomy/perception.yaml").child("cameras"),
                    "camera_file");
  const auto landing = files_by_name(
      ParameterNode::load_file(kModels / "cameras/roles.yaml").child("landing"), "file");
  ASSERT_FALSE(perception.empty());
  EXPECT_EQ(perception, landing);
  for (const auto& [name, file] : perception) {
    EXPECT_TRUE(std::filesystem::exists(kModels / "cameras" / (file + ".yaml"))) << name;
  }
}

}  // namespace
