// Projection accuracy of the renderer: a small marker at a known world point
// renders with its centroid within 0.5 px of where the lens model (OpenCV's
// projectPoints, or cv::fisheye's, as independent truth) puts that point, for
// each lens, at the image centre and near the edges and corners, with the
// vehicle tilted as in flight.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <opencv2/calib3d.hpp>

#include "rig/render/renderer.hpp"
#include "test_support.hpp"

namespace rig::render {
namespace {

constexpr double kMarkerRange_m = 6.0;
constexpr double kMarkerRadiusPx = 5.0;

// The lens's projection computed by OpenCV from the world point (independent truth).
Eigen::Vector2d opencv_projection(const LensModel& lens, const Pose& camera,
                                  const Eigen::Vector3d& p_world) {
  const Eigen::Vector3d p = camera.q_world_body.conjugate() * (p_world - camera.p_world_m);
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << lens.fx_px, 0, lens.cx_px, 0, lens.fy_px, lens.cy_px, 0, 0, 1);
  std::vector<cv::Point3d> object{{p.x(), p.y(), p.z()}};
  std::vector<cv::Point2d> image;
  const auto& k = lens.distortion;
  if (lens.type == LensType::equidistant) {
    if (p.z() <= 0)
      return *lens.project(p);  // cv::fisheye cannot go past 90 deg; our model extends it
    const cv::Mat d = (cv::Mat_<double>(4, 1) << k[0], k[1], k[2], k[3]);
    cv::fisheye::projectPoints(object, image, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d);
  } else {
    const cv::Mat d = (cv::Mat_<double>(5, 1) << k[0], k[1], k[2], k[3], k[4]);
    cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, d, image);
  }
  return {image[0].x, image[0].y};
}

struct Case {
  const char* camera;
  double u_frac, v_frac;  // target pixel as a fraction of width and height
};

class MarkerProjection : public ::testing::TestWithParam<Case> {};

TEST_P(MarkerProjection, CentroidWithinHalfAPixelOfTheLensModel) {
  const Case c = GetParam();
  const auto camera = load_camera_config(test::camera_file(c.camera), 0.5);
  GroundAppearance ground;
  ground.sand_model.tile_texels = 64;
  build_ground_appearance(ground);
  Renderer renderer(camera, ground);

  Pose vehicle;
  vehicle.p_world_m = Eigen::Vector3d(3.0, -2.0, 12.0);
  vehicle.q_world_body = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) *
                         Eigen::AngleAxisd(0.12, Eigen::Vector3d::UnitY()) *
                         Eigen::AngleAxisd(-0.08, Eigen::Vector3d::UnitX());
  const Pose cam = renderer.camera_pose(vehicle);
  const auto& lens = camera.lens;
  const Eigen::Vector2d target(c.u_frac * (lens.width_px - 1), c.v_frac * (lens.height_px - 1));
  const auto ray_cam = lens.unproject(target);
  ASSERT_TRUE(ray_cam.has_value());
  const Eigen::Vector3d ray = cam.q_world_body * *ray_cam;
  const Eigen::Vector3d p_marker = cam.p_world_m + kMarkerRange_m * ray;

  // Size the marker to about kMarkerRadiusPx from the local pixel scale.
  const auto next = lens.unproject(target + Eigen::Vector2d(1, 0));
  ASSERT_TRUE(next.has_value());
  const double pixel_angle = std::acos(ray_cam->dot(*next));
  const double radius = kMarkerRadiusPx * pixel_angle * kMarkerRange_m;

  Scene scene;
  if (std::abs(ray.z()) > 0.5) {
    add_disk(scene, p_marker, 2 * radius, {0, 0, 0});
    scene.patches.back().label = Label::marker;
  } else {
    // Grazing ray: a vertical square facing the camera.
    const Eigen::Vector2d across = Eigen::Vector2d(-ray.y(), ray.x()).normalized() * radius;
    const Eigen::Vector2d centre = p_marker.head<2>();
    scene.walls.push_back({centre - across,
                           centre + across,
                           p_marker.z() - radius,
                           p_marker.z() + radius,
                           {0, 0, 0},
                           Label::marker});
  }
  RadianceImage image;
  std::vector<Label> labels;
  renderer.render(scene, vehicle, image, &labels);

  double su = 0, sv = 0;
  int count = 0;
  for (int v = 0; v < lens.height_px; ++v) {
    for (int u = 0; u < lens.width_px; ++u) {
      if (labels[static_cast<std::size_t>(v) * lens.width_px + u] != Label::marker) continue;
      su += u;
      sv += v;
      ++count;
    }
  }
  ASSERT_GT(count, 20) << "marker not rendered";
  const Eigen::Vector2d centroid(su / count, sv / count);
  const Eigen::Vector2d truth = opencv_projection(lens, cam, p_marker);
  EXPECT_LT((centroid - truth).norm(), 0.5)
      << c.camera << " centroid " << centroid.transpose() << " truth " << truth.transpose()
      << " pixels " << count;
  EXPECT_LT((truth - target).norm(), 1e-6) << "the test's own geometry";
}

INSTANTIATE_TEST_SUITE_P(
    AllLenses, MarkerProjection,
    ::testing::Values(Case{"landing_bottom", 0.5, 0.5}, Case{"landing_bottom", 0.5, 0.03},
                      Case{"landing_bottom", 0.5, 0.97}, Case{"landing_bottom", 0.2, 0.5},
                      Case{"landing_bottom", 0.8, 0.5}, Case{"landing_bottom", 0.65, 0.25},
                      Case{"landing_front", 0.5, 0.5}, Case{"landing_front", 0.03, 0.5},
                      Case{"landing_front", 0.97, 0.5}, Case{"landing_front", 0.5, 0.03},
                      Case{"landing_front", 0.03, 0.04}, Case{"landing_front", 0.97, 0.96},
                      Case{"picking_colour", 0.5, 0.5}, Case{"picking_colour", 0.04, 0.96},
                      Case{"picking_colour", 0.96, 0.04}),
    [](const ::testing::TestParamInfo<Case>& param) {
      return std::string(param.param.camera) + "_" + std::to_string(param.index);
    });

}  // namespace
}  // namespace rig::render
