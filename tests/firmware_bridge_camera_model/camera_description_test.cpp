// The camera files as one description: what the loader reads, that the mounts
// look where the files say in both body frames, and that bad files are named.
#include "firmware_bridge/camera_model/camera_description.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "camera_files.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace firmware_bridge::camera_model {
namespace {

using firmware_bridge::params::ParameterError;
using firmware_bridge::params::ParameterNode;
constexpr double kDeg = std::numbers::pi / 180.0;

TEST(CameraDescription, ReadsLensFormatRateAndIdFromTheFile) {
  const auto bottom = load_camera_description(test::camera_file("landing_bottom"));
  EXPECT_EQ(bottom.name, "landing_bottom");
  EXPECT_EQ(bottom.camera_id, 0);
  EXPECT_EQ(bottom.format, PixelFormat::mono8);
  EXPECT_DOUBLE_EQ(bottom.rate_hz, 40.0);
  EXPECT_EQ(bottom.lens.type, LensType::equidistant);
  EXPECT_EQ(bottom.lens.width_px, 1920);
  EXPECT_EQ(bottom.lens.height_px, 1200);
  EXPECT_DOUBLE_EQ(bottom.lens.fx_px, 344.21);
  EXPECT_DOUBLE_EQ(bottom.lens.distortion[0], 0.01);
  EXPECT_DOUBLE_EQ(bottom.lens.distortion[2], 0.0005);
  EXPECT_DOUBLE_EQ(bottom.lens.max_half_angle_rad, 97.5 * kDeg);
  const auto front = load_camera_description(test::camera_file("landing_front"));
  EXPECT_EQ(front.lens.type, LensType::radtan);
  EXPECT_EQ(front.lens.distortion_count(), 5);
  EXPECT_DOUBLE_EQ(front.lens.distortion[3], -0.0003);  // p2
  EXPECT_EQ(load_camera_description(test::camera_file("picking_colour")).format, PixelFormat::rgb8);
  const auto half = load_camera_description(test::camera_file("landing_front"), 0.5);
  EXPECT_EQ(half.lens.width_px, 960);
  EXPECT_DOUBLE_EQ(half.lens.fx_px, 0.5 * front.lens.fx_px);
}

TEST(CameraDescription, MountsLookWhereTheFilesSay) {
  const auto bottom = load_camera_description(test::camera_file("landing_bottom"));
  const auto front = load_camera_description(test::camera_file("landing_front"));
  const Eigen::Vector3d axis_bottom = bottom.mount.R_body_camera.col(2);
  EXPECT_LT((axis_bottom - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // Image up (-y optical) points to body forward on the bottom camera.
  EXPECT_LT((-bottom.mount.R_body_camera.col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(bottom.mount.p_body_camera_m, Eigen::Vector3d(0.0, 0.0, -0.12));
  const Eigen::Vector3d axis_front = front.mount.R_body_camera.col(2);
  EXPECT_NEAR(std::asin(-axis_front.z()) / kDeg, 30.0, 1e-9);
  EXPECT_NEAR(axis_front.y(), 0.0, 1e-12);
  EXPECT_GT(axis_front.x(), 0.0);
}

TEST(Mount, BothBodyFramesGiveTheSameRotationToRounding) {
  const Eigen::Matrix3d R_frd_flu = Eigen::Vector3d(1, -1, -1).asDiagonal();
  for (double yaw : {0.0, 30.0, -135.0, 180.0}) {
    for (double pitch : {-90.0, -10.0, 0.0, 30.0, 90.0}) {
      for (double roll : {0.0, 15.0, -170.0}) {
        const Eigen::Matrix3d R = mount_rotation(yaw * kDeg, pitch * kDeg, roll * kDeg);
        const Eigen::Matrix3d R_frd = mount_rotation_frd(yaw * kDeg, pitch * kDeg, roll * kDeg);
        EXPECT_LT((R_frd - R_frd_flu * R).norm(), 1e-14) << yaw << " " << pitch << " " << roll;
        EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
        EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
        EXPECT_NEAR(R_frd.determinant(), 1.0, 1e-14);
      }
    }
  }
}

TEST(Mount, BodyFrdIsTheSameMountTurnedAboutX) {
  const CameraMount m = make_mount({0.15, 0.0, -0.05}, 20 * kDeg, 30 * kDeg, 5 * kDeg);
  const BodyFrdMount frd = to_body_frd(m);
  const Eigen::Matrix3d R_frd_flu = Eigen::Vector3d(1, -1, -1).asDiagonal();
  EXPECT_EQ(frd.p_body_camera_m, Eigen::Vector3d(0.15, 0.0, 0.05));
  EXPECT_FALSE(std::signbit(frd.p_body_camera_m.y()));  // a zero stays +0
  EXPECT_LT((frd.R_body_camera - R_frd_flu * m.R_body_camera).norm(), 1e-15);
  // A camera yawed left (FLU yaw +20 deg) looks to negative y in FRD.
  EXPECT_LT(frd.R_body_camera.col(2).y(), 0.0);
  // Straight down with no yaw: image top forward, image x to the right, exact zeros +0.
  const BodyFrdMount down = to_body_frd(make_mount({0, 0, -0.12}, 0.0, 90 * kDeg, 0.0));
  EXPECT_EQ(down.R_body_camera.col(0), Eigen::Vector3d(-0.0, 1.0, 0.0));
  EXPECT_FALSE(std::signbit(down.R_body_camera(1, 2)));
}

TEST(CameraDescription, BadFilesAreReportedWithFileLineAndKey) {
  std::ifstream in(test::camera_file("landing_front"));
  std::stringstream text;
  text << in.rdbuf();
  const std::string good = text.str();
  auto error_of = [](const std::string& yaml) -> std::string {
    try {
      load_camera_description(ParameterNode::load_text(yaml, "c.yaml").child("camera"));
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(good), "");
  std::string bad_model = good;
  bad_model.replace(bad_model.find("model: radtan"), 13, "model: rad");
  EXPECT_NE(error_of(bad_model).find("model"), std::string::npos) << error_of(bad_model);
  std::string bad_format = good;
  bad_format.replace(bad_format.find("pixel_format: mono8"), 19, "pixel_format: yuv");
  EXPECT_NE(error_of(bad_format).find("pixel_format"), std::string::npos);
  std::string no_p2 = good;
  no_p2.replace(no_p2.find("p2:"), 3, "q2:");
  EXPECT_NE(error_of(no_p2).find("p2"), std::string::npos) << error_of(no_p2);
  std::string bad_range = good;
  bad_range.replace(bad_range.find("pitch_down_deg: {value: 30.0"), 28,
                    "pitch_down_deg: {value: 95.0");
  EXPECT_NE(error_of(bad_range).find("c.yaml:"), std::string::npos) << error_of(bad_range);
}

}  // namespace
}  // namespace firmware_bridge::camera_model
