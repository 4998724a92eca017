// Camera model and ground frame against independent geometry: the shared lens
// model (firmware_bridge/camera_model) against OpenCV's cv::fisheye and
// cv::projectPoints / cv::undistortPoints, which perception called before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>
#include <sstream>

#include "autonomy/perception/ground_frame.hpp"
#include "firmware_bridge/camera_model/camera_description.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using perception_test::attitude;

TEST(CameraModel, ConfigLoadsBothCamerasWithTheirLensModels) {
  const PerceptionConfig cfg = perception_test::repository_config();
  ASSERT_EQ(cfg.cameras.size(), 2u);
  EXPECT_EQ(cfg.cameras[0].lens.type, LensType::equidistant);
  EXPECT_EQ(cfg.cameras[1].lens.type, LensType::radtan);
  EXPECT_NEAR(cfg.cameras[0].max_incidence_rad, 97.5 * M_PI / 180, 1e-9);
  EXPECT_NEAR(cfg.cameras[1].max_incidence_rad, 50.0 * M_PI / 180, 1e-9);
  // Bottom camera looks down with image top towards forward.
  const Eigen::Matrix3d& R = cfg.cameras[0].R_body_camera;
  EXPECT_TRUE((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE((R * -Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d::UnitX()));
  // Front camera: optical axis 30 deg below forward.
  const Eigen::Vector3d axis = cfg.cameras[1].R_body_camera * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::asin(axis.z()), 30.0 * M_PI / 180, 1e-12);
  EXPECT_NEAR(axis.y(), 0.0, 1e-12);
  // Below and in front of the body origin (FRD: z down).
  EXPECT_EQ(cfg.cameras[0].p_body_camera_m, Eigen::Vector3d(0.0, 0.0, 0.12));
  EXPECT_EQ(cfg.cameras[1].p_body_camera_m, Eigen::Vector3d(0.15, 0.0, 0.05));
}

// The lens and the mount are the camera file's, the one the rig renders with.
TEST(CameraModel, LensAndMountAreTheCameraFilesOnes) {
  namespace cm = firmware_bridge::camera_model;
  const PerceptionConfig cfg = perception_test::repository_config();
  const std::string cameras = perception_test::repository_root() + "/models/cameras/";
  for (const auto& [index, file] : {std::pair{0, "landing_bottom"}, {1, "landing_front"}}) {
    const CameraModel& cam = cfg.cameras[static_cast<std::size_t>(index)];
    const cm::CameraDescription d = cm::load_camera_description(cameras + file + ".yaml");
    EXPECT_EQ(cam.lens.type, d.lens.type) << file;
    EXPECT_EQ(cam.width_px(), d.lens.width_px) << file;
    EXPECT_EQ(cam.height_px(), d.lens.height_px) << file;
    EXPECT_EQ(cam.lens.fx_px, d.lens.fx_px) << file;
    EXPECT_EQ(cam.lens.cy_px, d.lens.cy_px) << file;
    EXPECT_EQ(cam.lens.distortion, d.lens.distortion) << file;
    const cm::BodyFrdMount frd = cm::to_body_frd(d.mount);
    EXPECT_EQ(cam.R_body_camera, frd.R_body_camera) << file;
    EXPECT_EQ(cam.p_body_camera_m, frd.p_body_camera_m) << file;
    EXPECT_LE(cam.max_incidence_rad, d.lens.max_half_angle_rad + 1e-12) << file;
  }
}

// OpenCV's functions, as perception called them before the shared lens model:
// the cross-check of project_points and unproject_pixels.
std::vector<cv::Point2d> opencv_project(const CameraModel& cam,
                                        const std::vector<cv::Point3d>& p_camera) {
  std::vector<cv::Point2d> out;
  if (cam.lens.type == LensType::equidistant) {
    std::vector<cv::Point2d> normalised;
    for (const auto& p : p_camera) normalised.emplace_back(p.x / p.z, p.y / p.z);
    cv::fisheye::distortPoints(normalised, out, cam.K(), cam.D());
  } else {
    cv::projectPoints(p_camera, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cam.K(), cam.D(), out);
  }
  return out;
}

std::vector<Eigen::Vector3d> opencv_unproject(const CameraModel& cam,
                                              const std::vector<cv::Point2d>& pixels) {
  std::vector<cv::Point2d> normalised;
  if (cam.lens.type == LensType::equidistant) {
    cv::fisheye::undistortPoints(
        pixels, normalised, cam.K(), cam.D(), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-14));
  } else {
    cv::undistortPoints(
        pixels, normalised, cam.K(), cam.D(), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-14));
  }
  std::vector<Eigen::Vector3d> rays;
  for (const auto& n : normalised) rays.push_back(Eigen::Vector3d(n.x, n.y, 1.0).normalized());
  return rays;
}

// Seeded random directions within the camera's usable field (and 85 deg).
std::vector<cv::Point3d> random_points(const CameraModel& cam, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double max_angle = std::min(cam.max_incidence_rad, 85.0 * M_PI / 180);
  std::vector<cv::Point3d> out;
  for (int i = 0; i < count; ++i) {
    const double theta = std::acos(1 - u(rng) * (1 - std::cos(max_angle)));
    const double phi = 2 * M_PI * u(rng);
    const double range = 0.5 + 50 * u(rng);
    out.emplace_back(range * std::sin(theta) * std::cos(phi),
                     range * std::sin(theta) * std::sin(phi), range * std::cos(theta));
  }
  return out;
}

// project_points / unproject_pixels, the shared lens model and OpenCV called
// directly agree: to sub-micro-pixels, and rays to 1e-8 rad.
TEST(CameraModel, ProjectionEqualsOpenCvToSubMicroPixels) {
  const PerceptionConfig cfg = perception_test::repository_config();
  for (const double scale : {1.0, 0.5}) {
    for (const CameraModel& full : cfg.cameras) {
      const CameraModel cam = full.scaled(scale);
      const auto points = random_points(cam, 5000, 21);
      std::vector<cv::Point2d> ours;
      project_points(cam, points, ours);
      const auto theirs = opencv_project(cam, points);
      for (std::size_t i = 0; i < points.size(); ++i) {
        ASSERT_GT(ours[i].x, -1e5) << cam.name << " point " << points[i];
        EXPECT_NEAR(ours[i].x, theirs[i].x, 1e-7) << cam.name;
        EXPECT_NEAR(ours[i].y, theirs[i].y, 1e-7) << cam.name;
        const auto shared =
            cam.lens.project(Eigen::Vector3d(points[i].x, points[i].y, points[i].z));
        ASSERT_TRUE(shared.has_value()) << cam.name;
        EXPECT_NEAR(shared->x(), theirs[i].x, 1e-7) << cam.name;
        EXPECT_NEAR(shared->y(), theirs[i].y, 1e-7) << cam.name;
      }
    }
  }
}

TEST(CameraModel, UnprojectionEqualsOpenCvAndRoundTrips) {
  const PerceptionConfig cfg = perception_test::repository_config();
  for (const CameraModel& cam : cfg.cameras) {
    const auto points = random_points(cam, 3000, 23);
    std::vector<cv::Point2d> px;
    project_points(cam, points, px);
    std::vector<Eigen::Vector3d> ours;
    unproject_pixels(cam, px, ours);
    const auto theirs = opencv_unproject(cam, px);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector3d truth =
          Eigen::Vector3d(points[i].x, points[i].y, points[i].z).normalized();
      ASSERT_FALSE(ours[i].isZero()) << cam.name << " pixel " << px[i];
      EXPECT_LT((ours[i] - truth).norm(), 1e-9) << cam.name << " pixel " << px[i];
      EXPECT_LT((ours[i] - theirs[i]).norm(), 1e-8) << cam.name << " pixel " << px[i];
      const auto shared = cam.lens.unproject(Eigen::Vector2d(px[i].x, px[i].y));
      ASSERT_TRUE(shared.has_value()) << cam.name << " pixel " << px[i];
      EXPECT_LT((*shared - theirs[i]).norm(), 1e-8) << cam.name << " pixel " << px[i];
      EXPECT_LT((*shared - truth).norm(), 1e-9) << cam.name << " pixel " << px[i];
    }
  }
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
  unproject_pixels(cam, {cv::Point2d(cam.lens.cx_px + 590, cam.lens.cy_px)}, back);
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
  const std::string cameras = perception_test::repository_root() + "/models/cameras";
  auto error_of = [&](const std::string& yaml) -> std::string {
    try {
      autonomy::perception::load_perception_config(ParameterNode::load_text(yaml, "p.yaml"),
                                                   cameras);
    } catch (const ParameterError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of(good), "");
  std::string bad_file = good;
  bad_file.replace(bad_file.find("camera_file: landing_front"), 26, "camera_file: landing_rear");
  EXPECT_NE(error_of(bad_file).find("camera_file"), std::string::npos) << error_of(bad_file);
  std::string wide = good;
  // The front lens's field is 120 deg: perception cannot use more.
  wide.replace(wide.find("field_of_view_deg: {value: 100.0"), 32,
               "field_of_view_deg: {value: 130.0");
  EXPECT_NE(error_of(wide).find("field_of_view_deg"), std::string::npos) << error_of(wide);
  std::string bad_range = good;
  bad_range.replace(bad_range.find("rho_min_px: {value: 20"), 22, "rho_min_px: {value: 2");
  EXPECT_NE(error_of(bad_range).find("p.yaml:"), std::string::npos) << error_of(bad_range);
  EXPECT_NE(error_of("pattern: {}\n").find("platform_side_m"), std::string::npos);
}

}  // namespace
