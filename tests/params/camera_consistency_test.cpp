// The autonomy's perception must model the same cameras the rig renders: a
// mismatch in focal length, distortion or mount would bias every detection.
// models/cameras/*.yaml (the rig, body FLU) and models/autonomy/perception.yaml
// (the autonomy, body FRD) describe the same lenses and must agree.
#include <gtest/gtest.h>

#include "firmware_bridge/params/parameter_file.hpp"

namespace {

using firmware_bridge::params::ParameterNode;
const std::filesystem::path kModels = std::filesystem::path(HILRIG_TEST_SOURCE_DIR) / "models";

ParameterNode perception_camera(const std::string& name) {
  const auto cameras =
      ParameterNode::load_file(kModels / "autonomy/perception.yaml").child("cameras");
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (cameras.element(i).text("name") == name) return cameras.element(i);
  }
  ADD_FAILURE() << "perception.yaml has no camera " << name;
  return cameras.element(0);
}

void expect_same_lens(const std::string& rig_file, const std::string& perception_name,
                      const std::vector<std::string>& distortion_keys) {
  const auto rig = ParameterNode::load_file(kModels / "cameras" / rig_file).child("camera");
  const auto lens = rig.child("lens");
  const auto mount = rig.child("mount");
  const auto cam = perception_camera(perception_name);
  for (const char* key : {"width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px"}) {
    EXPECT_DOUBLE_EQ(lens.number(key), cam.number(key)) << rig_file << " " << key;
  }
  const auto d = cam.numbers("distortion", distortion_keys.size());
  for (std::size_t i = 0; i < distortion_keys.size(); ++i) {
    EXPECT_DOUBLE_EQ(lens.number(distortion_keys[i]), d[i])
        << rig_file << " " << distortion_keys[i];
  }
  EXPECT_DOUBLE_EQ(mount.number("pitch_down_deg"), cam.number("mount_pitch_down_deg")) << rig_file;
  // Yaw: the rig's is about body up (left positive), perception's towards the right.
  EXPECT_DOUBLE_EQ(mount.number("yaw_deg"), -cam.number("mount_yaw_deg") + 0.0) << rig_file;
  const auto p_flu = mount.numbers("p_body_m", 3);
  const auto p_frd = cam.numbers("p_body_camera_m", 3);
  EXPECT_DOUBLE_EQ(p_flu[0], p_frd[0]) << rig_file;
  EXPECT_DOUBLE_EQ(p_flu[1], -p_frd[1]) << rig_file;
  EXPECT_DOUBLE_EQ(p_flu[2], -p_frd[2]) << rig_file;
}

TEST(CameraConsistency, BottomFisheyeIsTheSameLensOnBothSides) {
  expect_same_lens("landing_bottom.yaml", "bottom", {"k1", "k2", "k3", "k4"});
}

TEST(CameraConsistency, FrontCameraIsTheSameLensOnBothSides) {
  // OpenCV's order: k1 k2 p1 p2 k3.
  expect_same_lens("landing_front.yaml", "front", {"k1", "k2", "p1", "p2", "k3"});
}

}  // namespace
