// Lens models against OpenCV as independent truth: our projection must equal
// cv::fisheye::projectPoints / cv::projectPoints, and OpenCV's undistortion must
// invert our pixels, so the autonomy can use OpenCV on rendered images.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <random>

#include "rig/render/camera_config.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

cv::Mat camera_matrix(const LensModel& lens) {
  return (cv::Mat_<double>(3, 3) << lens.fx_px, 0, lens.cx_px, 0, lens.fy_px, lens.cy_px, 0, 0, 1);
}

// Random directions off the optical axis by up to max_angle, at random distances.
std::vector<Eigen::Vector3d> random_points(double max_angle, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i) {
    const double theta = std::acos(1 - u(rng) * (1 - std::cos(max_angle)));
    const double phi = 2 * std::numbers::pi * u(rng);
    const double range = 0.5 + 50 * u(rng);
    out.emplace_back(range * std::sin(theta) * std::cos(phi),
                     range * std::sin(theta) * std::sin(phi), range * std::cos(theta));
  }
  return out;
}

TEST(Lens, EquidistantMatchesCvFisheyeProjectPoints) {
  const auto cam = load_camera_config(test::camera_file("landing_bottom"));
  ASSERT_EQ(cam.lens.type, LensType::equidistant);
  const auto points = random_points(88 * kDeg, 2000, 7);
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  const cv::Mat d = (cv::Mat_<double>(4, 1) << cam.lens.distortion[0], cam.lens.distortion[1],
                     cam.lens.distortion[2], cam.lens.distortion[3]);
  cv::fisheye::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                             camera_matrix(cam.lens), d);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto ours = cam.lens.project(points[i]);
    ASSERT_TRUE(ours.has_value());
    EXPECT_NEAR(ours->x(), image[i].x, 1e-6);
    EXPECT_NEAR(ours->y(), image[i].y, 1e-6);
  }
}

TEST(Lens, RadtanMatchesCvProjectPoints) {
  for (const char* name : {"landing_front", "picking_colour"}) {
    const auto cam = load_camera_config(test::camera_file(name));
    ASSERT_EQ(cam.lens.type, LensType::radtan);
    const auto points = random_points(55 * kDeg, 2000, 11);
    std::vector<cv::Point3d> object;
    for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
    std::vector<cv::Point2d> image;
    const auto& k = cam.lens.distortion;
    const cv::Mat d = (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(cam.lens), d,
                      image);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto ours = cam.lens.project(points[i]);
      ASSERT_TRUE(ours.has_value());
      EXPECT_NEAR(ours->x(), image[i].x, 1e-6) << name;
      EXPECT_NEAR(ours->y(), image[i].y, 1e-6) << name;
    }
  }
}

TEST(Lens, OpenCvUndistortionInvertsOurPixels) {
  const auto fish = load_camera_config(test::camera_file("landing_bottom")).lens;
  const auto pin = load_camera_config(test::camera_file("landing_front")).lens;
  for (const auto& p : random_points(80 * kDeg, 300, 3)) {
    const auto px = fish.project(p);
    std::vector<cv::Point2d> in{{px->x(), px->y()}}, out;
    const cv::Mat d = (cv::Mat_<double>(4, 1) << fish.distortion[0], fish.distortion[1],
                       fish.distortion[2], fish.distortion[3]);
    cv::fisheye::undistortPoints(in, out, camera_matrix(fish), d);
    EXPECT_NEAR(out[0].x, p.x() / p.z(), 1e-5 * std::max(1.0, std::abs(p.x() / p.z())));
    EXPECT_NEAR(out[0].y, p.y() / p.z(), 1e-5 * std::max(1.0, std::abs(p.y() / p.z())));
  }
  for (const auto& p : random_points(45 * kDeg, 300, 4)) {
    const auto px = pin.project(p);
    std::vector<cv::Point2d> in{{px->x(), px->y()}}, out;
    const auto& k = pin.distortion;
    const cv::Mat d = (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
    cv::undistortPoints(
        in, out, camera_matrix(pin), d, cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    EXPECT_NEAR(out[0].x, p.x() / p.z(), 1e-6);
    EXPECT_NEAR(out[0].y, p.y() / p.z(), 1e-6);
  }
}

TEST(Lens, UnprojectInvertsProjectIncludingBeyondNinetyDegrees) {
  for (const char* name : test::kCameraNames) {
    const auto lens = load_camera_config(test::camera_file(name)).lens;
    const double max_angle = lens.type == LensType::equidistant ? 97 * kDeg : 47 * kDeg;
    for (const auto& p : random_points(max_angle, 500, 5)) {
      const auto px = lens.project(p);
      ASSERT_TRUE(px.has_value());
      const auto ray = lens.unproject(*px);
      ASSERT_TRUE(ray.has_value()) << name << " at " << px->transpose();
      EXPECT_LT((*ray - p.normalized()).norm(), 1e-9) << name;
    }
  }
}

TEST(Lens, FieldsOfViewAreTheCamerasOnesAndBeyondTheCircleIsDark) {
  const auto fish = load_camera_config(test::camera_file("landing_bottom")).lens;
  // The 195 deg circle just fills the 1200 px height.
  const auto edge = fish.project(Eigen::Vector3d(std::sin(97.5 * kDeg), 0, std::cos(97.5 * kDeg)));
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->x() - fish.cx_px, 600.0, 0.5);
  EXPECT_FALSE(
      fish.project(Eigen::Vector3d(std::sin(98 * kDeg), 0, std::cos(98 * kDeg))).has_value());
  EXPECT_FALSE(fish.unproject({fish.cx_px + 640, fish.cy_px}).has_value());
  // 85 deg horizontal for the pinhole lenses.
  const auto pin = load_camera_config(test::camera_file("landing_front")).lens;
  const auto left = pin.unproject({-0.5, pin.cy_px});
  const auto right = pin.unproject({pin.width_px - 0.5, pin.cy_px});
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(std::acos(left->dot(*right)) / kDeg, 85.0, 0.5);
}

TEST(Lens, ScalingKeepsTheFieldOfView) {
  const auto lens = load_camera_config(test::camera_file("landing_front")).lens;
  const auto small = lens.scaled(0.25);
  EXPECT_EQ(small.width_px, 480);
  EXPECT_EQ(small.height_px, 300);
  const Eigen::Vector3d p(1.0, -0.7, 2.0);
  const auto a = lens.project(p), b = small.project(p);
  // The image's edge (-0.5) is the fixed point of the scaling.
  EXPECT_NEAR((a->x() + 0.5) * 0.25 - 0.5, b->x(), 1e-9);
  EXPECT_NEAR((a->y() + 0.5) * 0.25 - 0.5, b->y(), 1e-9);
}

TEST(CameraConfig, MountsLookWhereTheFilesSay) {
  const auto bottom = load_camera_config(test::camera_file("landing_bottom"));
  const auto front = load_camera_config(test::camera_file("landing_front"));
  const Eigen::Vector3d axis_bottom = bottom.mount.R_body_camera.col(2);
  EXPECT_LT((axis_bottom - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // Image up (-y optical) points to body forward on the bottom camera.
  EXPECT_LT((-bottom.mount.R_body_camera.col(1) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  const Eigen::Vector3d axis_front = front.mount.R_body_camera.col(2);
  EXPECT_NEAR(std::asin(-axis_front.z()) / kDeg, 30.0, 1e-9);
  EXPECT_NEAR(axis_front.y(), 0.0, 1e-12);
  EXPECT_GT(axis_front.x(), 0.0);
  EXPECT_EQ(front.format, PixelFormat::mono8);
  EXPECT_EQ(load_camera_config(test::camera_file("picking_colour")).format, PixelFormat::rgb8);
  EXPECT_DOUBLE_EQ(front.rate_hz, 40.0);
}

}  // namespace
}  // namespace rig::render
