// Lens models against OpenCV as independent truth: our projection must equal
// cv::fisheye::projectPoints / cv::projectPoints, and OpenCV's undistortion must
// invert our pixels, so the autonomy can use OpenCV on rendered images and the
// renderer and the perception agree on every pixel.
#include "firmware_bridge/camera_model/lens.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <random>

#include "camera_files.hpp"
#include "firmware_bridge/camera_model/camera_description.hpp"

namespace firmware_bridge::camera_model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
// Sub-micro-pixel: the two implementations differ by rounding only.
constexpr double kSameProjectionPx = 1e-7;

cv::Mat camera_matrix(const LensModel& lens) {
  return (cv::Mat_<double>(3, 3) << lens.fx_px, 0, lens.cx_px, 0, lens.fy_px, lens.cy_px, 0, 0, 1);
}

cv::Mat distortion(const LensModel& lens) {
  cv::Mat d(lens.distortion_count(), 1, CV_64F);
  for (int i = 0; i < lens.distortion_count(); ++i) d.at<double>(i) = lens.distortion[i];
  return d;
}

LensModel lens_of(const char* name) {
  return load_camera_description(test::camera_file(name)).lens;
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

std::vector<cv::Point2d> opencv_project(const LensModel& lens,
                                        const std::vector<Eigen::Vector3d>& points) {
  std::vector<cv::Point3d> object;
  for (const auto& p : points) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  if (lens.type == LensType::equidistant) {
    cv::fisheye::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                               camera_matrix(lens), distortion(lens));
  } else {
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(lens),
                      distortion(lens), image);
  }
  return image;
}

TEST(Lens, EquidistantMatchesCvFisheyeProjectPoints) {
  const auto lens = lens_of("landing_bottom");
  ASSERT_EQ(lens.type, LensType::equidistant);
  const auto points = random_points(88 * kDeg, 5000, 7);
  const auto image = opencv_project(lens, points);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto ours = lens.project(points[i]);
    ASSERT_TRUE(ours.has_value());
    EXPECT_NEAR(ours->x(), image[i].x, kSameProjectionPx);
    EXPECT_NEAR(ours->y(), image[i].y, kSameProjectionPx);
  }
}

TEST(Lens, RadtanMatchesCvProjectPoints) {
  for (const char* name : {"landing_front", "picking_colour"}) {
    const auto lens = lens_of(name);
    ASSERT_EQ(lens.type, LensType::radtan);
    const auto points = random_points(55 * kDeg, 5000, 11);
    const auto image = opencv_project(lens, points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto ours = lens.project(points[i]);
      ASSERT_TRUE(ours.has_value());
      EXPECT_NEAR(ours->x(), image[i].x, kSameProjectionPx) << name;
      EXPECT_NEAR(ours->y(), image[i].y, kSameProjectionPx) << name;
    }
  }
}

TEST(Lens, ScaledLensesStillMatchOpenCv) {
  for (const char* name : test::kCameraNames) {
    const auto lens = lens_of(name).scaled(0.5);
    const double max_angle = lens.type == LensType::equidistant ? 88 * kDeg : 47 * kDeg;
    const auto points = random_points(max_angle, 1000, 13);
    const auto image = opencv_project(lens, points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto ours = lens.project(points[i]);
      ASSERT_TRUE(ours.has_value());
      EXPECT_NEAR(ours->x(), image[i].x, kSameProjectionPx) << name;
      EXPECT_NEAR(ours->y(), image[i].y, kSameProjectionPx) << name;
    }
  }
}

TEST(Lens, OpenCvUndistortionInvertsOurPixels) {
  const auto fish = lens_of("landing_bottom");
  const auto pin = lens_of("landing_front");
  for (const auto& p : random_points(80 * kDeg, 300, 3)) {
    const auto px = fish.project(p);
    std::vector<cv::Point2d> in{{px->x(), px->y()}}, out;
    cv::fisheye::undistortPoints(in, out, camera_matrix(fish), distortion(fish));
    EXPECT_NEAR(out[0].x, p.x() / p.z(), 1e-5 * std::max(1.0, std::abs(p.x() / p.z())));
    EXPECT_NEAR(out[0].y, p.y() / p.z(), 1e-5 * std::max(1.0, std::abs(p.y() / p.z())));
  }
  for (const auto& p : random_points(45 * kDeg, 300, 4)) {
    const auto px = pin.project(p);
    std::vector<cv::Point2d> in{{px->x(), px->y()}}, out;
    cv::undistortPoints(
        in, out, camera_matrix(pin), distortion(pin), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
    EXPECT_NEAR(out[0].x, p.x() / p.z(), 1e-6);
    EXPECT_NEAR(out[0].y, p.y() / p.z(), 1e-6);
  }
}

TEST(Lens, UnprojectOfOpenCvPixelsGivesTheRayBack) {
  for (const char* name : test::kCameraNames) {
    const auto lens = lens_of(name);
    const double max_angle = lens.type == LensType::equidistant ? 88 * kDeg : 47 * kDeg;
    const auto points = random_points(max_angle, 2000, 17);
    const auto image = opencv_project(lens, points);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto ray = lens.unproject({image[i].x, image[i].y});
      ASSERT_TRUE(ray.has_value()) << name << " at " << image[i];
      EXPECT_LT((*ray - points[i].normalized()).norm(), 1e-9) << name;
    }
  }
}

TEST(Lens, UnprojectInvertsProjectIncludingBeyondNinetyDegrees) {
  for (const char* name : test::kCameraNames) {
    const auto lens = lens_of(name);
    const double max_angle = lens.type == LensType::equidistant ? 97 * kDeg : 47 * kDeg;
    for (const auto& p : random_points(max_angle, 500, 5)) {
      const auto px = lens.project(p);
      ASSERT_TRUE(px.has_value());
      const auto ray = lens.unproject(*px);
      ASSERT_TRUE(ray.has_value()) << name << " at " << px->transpose();
      EXPECT_LT((*ray - p.normalized()).norm(), 1e-9) << name;
      const auto again = lens.project(*ray);
      ASSERT_TRUE(again.has_value());
      EXPECT_LT((*again - *px).norm(), 1e-6) << name;
    }
  }
}

TEST(Lens, FieldsOfViewAreTheCamerasOnesAndBeyondTheCircleIsDark) {
  const auto fish = lens_of("landing_bottom");
  // The 195 deg circle just fills the 1200 px height.
  const auto edge = fish.project(Eigen::Vector3d(std::sin(97.5 * kDeg), 0, std::cos(97.5 * kDeg)));
  ASSERT_TRUE(edge.has_value());
  EXPECT_NEAR(edge->x() - fish.cx_px, 600.0, 0.5);
  EXPECT_FALSE(
      fish.project(Eigen::Vector3d(std::sin(98 * kDeg), 0, std::cos(98 * kDeg))).has_value());
  EXPECT_FALSE(fish.unproject({fish.cx_px + 640, fish.cy_px}).has_value());
  // 85 deg horizontal for the pinhole lenses.
  const auto pin = lens_of("landing_front");
  const auto left = pin.unproject({-0.5, pin.cy_px});
  const auto right = pin.unproject({pin.width_px - 0.5, pin.cy_px});
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(std::acos(left->dot(*right)) / kDeg, 85.0, 0.5);
  EXPECT_FALSE(pin.project(Eigen::Vector3d(0, 0, -1)).has_value());
}

TEST(Lens, ScalingKeepsTheFieldOfView) {
  const auto lens = lens_of("landing_front");
  const auto small = lens.scaled(0.25);
  EXPECT_EQ(small.width_px, 480);
  EXPECT_EQ(small.height_px, 300);
  const Eigen::Vector3d p(1.0, -0.7, 2.0);
  const auto a = lens.project(p), b = small.project(p);
  // The image's edge (-0.5) is the fixed point of the scaling.
  EXPECT_NEAR((a->x() + 0.5) * 0.25 - 0.5, b->x(), 1e-9);
  EXPECT_NEAR((a->y() + 0.5) * 0.25 - 0.5, b->y(), 1e-9);
}

}  // namespace
}  // namespace firmware_bridge::camera_model
