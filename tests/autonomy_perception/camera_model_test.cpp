// Camera model and ground frame against independent geometry.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "autonomy/perception/ground_frame.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using perception_test::attitude;

TEST(CameraModel, ConfigLoadsBothCamerasWithTheirLensModels) {
  const PerceptionConfig cfg = perception_test::repository_config();
  ASSERT_EQ(cfg.cameras.size(), 2u);
  EXPECT_EQ(cfg.cameras[0].lens, LensModel::kFisheyeEquidistant);
  EXPECT_EQ(cfg.cameras[1].lens, LensModel::kPinholeRadTan);
  EXPECT_NEAR(cfg.cameras[0].max_incidence_rad, 97.5 * M_PI / 180, 1e-9);
  // Bottom camera looks down with image top towards forward.
  const Eigen::Matrix3d& R = cfg.cameras[0].R_body_camera;
  EXPECT_TRUE((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((R * -Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX()));
  // Front camera: optical axis 30 deg below forward.
  const Eigen::Vector3d axis = cfg.cameras[1].R_body_camera * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(axis.z()), 30.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
}

TEST(CameraModel, UnprojectInvertsOpenCvProjectionForBothLenses) {
  const PerceptionConfig cfg = perception_test::repository_config();
  for (const CameraModel& cam : cfg.cameras) {
    std::vector<cv::Point3d> rays;
    for (double az = 0; az < 2 * M_PI; az += 0.4) {
      for (double inc = 0.0; inc < std::min(cam.max_incidence_rad, 1.45); inc += 0.1) {
        rays.emplace_back(std::sin(inc) * std::cos(az), std::sin(inc) * std::sin(az),
                          std::cos(inc));
      }
    }
    std::vector<cv::Point2d> px;
    project_points(cam, rays, px);
    std::vector<cv::Point2d> inside;
    std::vector<Eigen::Vector3d> truth;
    for (std::size_t i = 0; i < px.size(); ++i) {
      if (!cam.inside(px[i].x, px[i].y)) continue;
      inside.push_back(px[i]);
      truth.emplace_back(rays[i].x, rays[i].y, rays[i].z);
    }
    ASSERT_GT(inside.size(), 20u) << cam.name;
    std::vector<Eigen::Vector3d> back;
    unproject_pixels(cam, inside, back);
    for (std::size_t i = 0; i < inside.size(); ++i) {
      ASSERT_FALSE(back[i].isZero()) << cam.name << " pixel " << inside[i];
      EXPECT_LT(std::acos(std::min(1.0, back[i].dot(truth[i]))), 1e-5) << cam.name;
    }
  }
}

TEST(CameraModel, FisheyeRaysBeyondNinetyDegreesAreRejectedNotFolded) {
  const PerceptionConfig cfg = perception_test::repository_config();
  const CameraModel& cam = cfg.cameras[0];
  // 95 deg incidence lies on the 195 deg lens but cannot be written as x/z, y/z.
  std::vector<cv::Point3d> rays = {{std::sin(1.658), 0, std::cos(1.658)}};
  std::vector<cv::Point2d> px;
  project_points(cam, rays, px);
  EXPECT_LT(px[0].x, 0);
  // A pixel near the edge of the image circle (about 96 deg) unprojects to nothing.
  std::vector<Eigen::Vector3d> back;
  unproject_pixels(cam, {cv::Point2d(cam.cx_px + 590, cam.cy_px)}, back);
  EXPECT_TRUE(back[0].isZero());
}

TEST(GroundFrame, PlanePointsRoundTripThroughTheCameraAndTheGroundFrame) {
  const PerceptionConfig cfg = perception_test::repository_config();
  for (const CameraModel& cam : cfg.cameras) {
    const Eigen::Quaterniond q = attitude(0.2, -0.15, 1.1);
    const GroundAlignedFrame f = make_ground_frame(cam, q, 9.0, 1.7);
    // r_z is gravity in camera coordinates.
    const Eigen::Vector3d g_cam = f.R_ground_camera.transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_TRUE(f.R_camera_aligned.col(2).isApprox(g_cam, 1e-12));
    EXPECT_NEAR(f.R_camera_aligned.determinant(), 1.0, 1e-12);
    // A plane point seen from the camera lies 9 - 1.7 m (minus the mount) below it.
    const Eigen::Vector3d p_rel = f.to_ground_relative(2.0, -3.0, f.height_m);
    const Eigen::Vector3d mount = q.toRotationMatrix() * cam.p_body_camera_m;
    EXPECT_NEAR(p_rel.z(), 9.0 - 1.7, 1e-12) << "pattern plane 7.3 m below the body origin";
    EXPECT_NEAR(f.height_m, 9.0 - 1.7 - mount.z(), 1e-12);
    const Eigen::Vector2d back = f.from_ground_relative(p_rel);
    EXPECT_NEAR(back.x(), 2.0, 1e-9);
    EXPECT_NEAR(back.y(), -3.0, 1e-9);
    Eigen::Vector2d xy;
    ASSERT_TRUE(f.to_plane(f.to_camera(2.0, -3.0).normalized(), 0.01, xy));
    EXPECT_NEAR(xy.x(), 2.0, 1e-9);
    EXPECT_NEAR(xy.y(), -3.0, 1e-9);
  }
}

}  // namespace

namespace {

TEST(PerceptionConfig, BadFilesAreReportedWithFileLineAndKey) {
  using firmware_bridge::params::ParameterError;
  using firmware_bridge::params::ParameterNode;
  std::ifstream in(perception_test::repository_root() + "/models/autonomy/perception.yaml");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  const std::string good = text.str();
  auto error_of = [](const std::string& yaml) -> std::string {
    try {
      autonomy::perception::load_perception_config(ParameterNode::load_text(yaml, "p.yaml"));
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(good), "");
  std::string bad_lens = good;
  bad_lens.replace(bad_lens.find("value: fisheye"), 14, "value: fishy");
  EXPECT_NE(error_of(bad_lens).find("lens"), std::string::npos) << error_of(bad_lens);
  std::string bad_dist = good;
  const std::string distortion = "[0.01, -0.002, 0.0005, 0.0]";
  bad_dist.replace(bad_dist.find(distortion), distortion.size(), "[0.02]");
  EXPECT_NE(error_of(bad_dist).find("distortion"), std::string::npos) << error_of(bad_dist);
  std::string bad_range = good;
  bad_range.replace(bad_range.find("rho_min_px: {value: 20"), 22, "rho_min_px: {value: 2");
  EXPECT_NE(error_of(bad_range).find("p.yaml:"), std::string::npos) << error_of(bad_range);
  EXPECT_NE(error_of("pattern: {}\n").find("platform_side_m"), std::string::npos);
}

}  // namespace
