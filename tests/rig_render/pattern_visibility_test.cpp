// The landing pattern appears in an image exactly when geometry says it is in
// the field of view: for seeded random relative poses, the platform's points
// are projected with OpenCV (independent of the renderer's ray casting); the
// rendered label image must contain platform pixels when some of them fall
// well inside the image and none when all fall well outside. Every pixel
// labelled as platform must have a ray that really hits the platform's top.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>
#include <random>

#include "rig/render/renderer.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

constexpr double kBorderPx =
    2.0;  // closer than this to the image edge is ambiguous at pixel sampling
constexpr int kPoses = 80;
constexpr int kSamplesPerSide = 41;
constexpr double kPixelDiskPx = 0.75;  // above sqrt(2)/2, plus the boundary's sampling error

std::vector<cv::Point2d> project_with_opencv(const LensModel& lens,
                                             const std::vector<Eigen::Vector3d>& p_cam) {
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << lens.fx_px, 0, lens.cx_px, 0, lens.fy_px, lens.cy_px, 0, 0, 1);
  std::vector<cv::Point3d> object;
  for (const auto& p : p_cam) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  const auto& k = lens.distortion;
  if (lens.type == LensType::equidistant) {
    const cv::Mat d = (cv::Mat_<double>(4, 1) << k[0], k[1], k[2], k[3]);
    cv::fisheye::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d);
  } else {
    const cv::Mat d = (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, image);
  }
  return image;
}

void check_camera(const char* name, std::uint64_t seed, double spread_m, double tilt_rad) {
  const auto camera = load_camera_config(test::camera_file(name), 0.25);
  const auto pattern = load_landing_pattern(test::models_dir() / "arenas" / "landing_pattern.yaml");
  GroundAppearance ground;
  ground.sand_model.tile_texels = 64;
  build_ground_appearance(ground);
  Renderer renderer(camera, ground);
  const auto& lens = camera.lens;
  // Within the lens's cone but cv::fisheye only handles points in front (theta < 90 deg):
  // treat the rest by our own model, whose agreement with OpenCV lens_test checks.
  const double margin_rad = kBorderPx / lens.fx_px;  // the image circle's edge is ambiguous too

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  int seen = 0, unseen = 0, ambiguous = 0;
  for (int trial = 0; trial < kPoses; ++trial) {
    const Eigen::Vector2d p_vehicle(20 * u(rng), 20 * u(rng));
    const double yaw_vehicle = std::numbers::pi * u(rng);
    Pose mav;
    mav.p_world_m = Eigen::Vector3d(p_vehicle.x() + spread_m * u(rng),
                                    p_vehicle.y() + spread_m * u(rng), 4 + 4 * (u(rng) + 1));
    mav.q_world_body = Eigen::AngleAxisd(std::numbers::pi * u(rng), Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(tilt_rad * u(rng), Eigen::Vector3d::UnitY()) *
                       Eigen::AngleAxisd(tilt_rad * u(rng), Eigen::Vector3d::UnitX());
    const Pose cam = renderer.camera_pose(mav);

    // Geometry: where do the platform top's points project?
    const Eigen::Vector2d ex(std::cos(yaw_vehicle), std::sin(yaw_vehicle)), ey(-ex.y(), ex.x());
    // Projected boundary of the platform, and interior points that are well inside the image.
    std::vector<Eigen::Vector2d> boundary, interior;
    int inside = 0, near = 0;
    for (int i = 0; i < kSamplesPerSide; ++i) {
      for (int j = 0; j < kSamplesPerSide; ++j) {
        const double a = (i / (kSamplesPerSide - 1.0) - 0.5) * pattern.platform_size_x_m;
        const double b = (j / (kSamplesPerSide - 1.0) - 0.5) * pattern.platform_size_y_m;
        const Eigen::Vector2d xy = p_vehicle + a * ex + b * ey;
        const Eigen::Vector3d p_world(xy.x(), xy.y(), pattern.platform_height_m);
        const Eigen::Vector3d p = cam.q_world_body.conjugate() * (p_world - cam.p_world_m);
        const double theta = std::acos(p.normalized().z());
        if (theta > lens.max_half_angle_rad + margin_rad) continue;  // outside the lens's cone
        const bool in_cone = theta < lens.max_half_angle_rad - margin_rad;
        Eigen::Vector2d px;
        if (theta > lens.max_half_angle_rad) {
          px = Eigen::Vector2d(-1e9, -1e9);  // beyond the image circle, yet near it
        } else if (p.z() > 1e-9) {
          const auto cvpx = project_with_opencv(lens, {p});
          px = {cvpx[0].x, cvpx[0].y};
        } else {
          px = *lens.project(p);
        }
        const bool well_inside =
            in_cone && px.x() >= -0.5 + kBorderPx && px.x() <= lens.width_px - 0.5 - kBorderPx &&
            px.y() >= -0.5 + kBorderPx && px.y() <= lens.height_px - 0.5 - kBorderPx;
        const bool close =
            !in_cone || (px.x() >= -0.5 - kBorderPx && px.x() <= lens.width_px - 0.5 + kBorderPx &&
                         px.y() >= -0.5 - kBorderPx && px.y() <= lens.height_px - 0.5 + kBorderPx);
        inside += well_inside;
        near += close;
        const bool edge = i == 0 || j == 0 || i == kSamplesPerSide - 1 || j == kSamplesPerSide - 1;
        if (edge) boundary.push_back(px);
        if (!edge && well_inside) interior.push_back(px);
      }
    }
    Scene scene;
    add_landing_vehicle(scene, pattern, p_vehicle, yaw_vehicle);
    RadianceImage image;
    std::vector<Label> labels;
    renderer.render(scene, mav, image, &labels);
    int pattern_pixels = 0;
    for (int v = 0; v < lens.height_px; ++v) {
      for (int uu = 0; uu < lens.width_px; ++uu) {
        if (labels[static_cast<std::size_t>(v) * lens.width_px + uu] != Label::landing_pattern)
          continue;
        ++pattern_pixels;
        // Exactness: this pixel's ray, from the lens model in double, hits the platform top.
        const Eigen::Vector3d ray = cam.q_world_body * *lens.unproject({double(uu), double(v)});
        const double t = (pattern.platform_height_m - cam.p_world_m.z()) / ray.z();
        ASSERT_GT(t, 0);
        const Eigen::Vector2d hit = (cam.p_world_m + t * ray).head<2>() - p_vehicle;
        EXPECT_LE(std::abs(hit.dot(ex)), pattern.platform_size_x_m / 2 + 1e-3);
        EXPECT_LE(std::abs(hit.dot(ey)), pattern.platform_size_y_m / 2 + 1e-3);
      }
    }
    // A projected region holding a disk of radius sqrt(2)/2 px contains a pixel centre,
    // so it must show; a thinner sliver may fall between pixel centres (ambiguous).
    double inradius = 0;
    for (const auto& q : interior) {
      double d = 1e9;
      for (const auto& b : boundary) d = std::min(d, (q - b).norm());
      inradius = std::max(inradius, d);
    }
    if (inside > 0 && inradius >= kPixelDiskPx) {
      ++seen;
      EXPECT_GT(pattern_pixels, 0) << name << " trial " << trial << ": geometry says visible";
    } else if (near == 0) {
      ++unseen;
      EXPECT_EQ(pattern_pixels, 0) << name << " trial " << trial << ": geometry says out of view";
    } else {
      ++ambiguous;
    }
  }
  // The seeded poses must exercise both outcomes.
  EXPECT_GT(seen, 5) << name;
  EXPECT_GT(unseen, 5) << name;
  ::testing::Test::RecordProperty(std::string(name) + "_ambiguous", ambiguous);
}

TEST(PatternVisibility, BottomFisheye) {
  check_camera("landing_bottom", 101, 60.0, 0.7);
}
TEST(PatternVisibility, FrontCamera) {
  check_camera("landing_front", 202, 15.0, 0.3);
}

}  // namespace
}  // namespace rig::render
