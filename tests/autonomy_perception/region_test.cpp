// The resolution region against an independent measure: the pattern's size in
// pixels from OpenCV's projection of its rim.
#include "autonomy/perception/region.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using perception_test::BodyPose;

// Smallest diameter in pixels of the pattern placed at plane point (x, y):
// the rim projected by OpenCV at 16 directions.
double pattern_px(const CameraModel& cam, const BodyPose& pose, const GroundAlignedFrame& f,
                  const PatternGeometry& g, double x, double y) {
  double smallest = 1e9;
  for (int k = 0; k < 8; ++k) {
    const double a = k * M_PI / 8;
    const double r = g.outer_radius_m();
    const Eigen::Vector3d p1 =
        f.to_ground_relative(x + r * std::cos(a), y + r * std::sin(a), f.height_m);
    const Eigen::Vector3d p2 =
        f.to_ground_relative(x - r * std::cos(a), y - r * std::sin(a), f.height_m);
    const cv::Point2d q1 =
        perception_test::project_ground_point(cam, pose, pose.p_ground_body_m + p1);
    const cv::Point2d q2 =
        perception_test::project_ground_point(cam, pose, pose.p_ground_body_m + p2);
    if (q1.x < 0 || q2.x < 0) return 0;
    smallest = std::min(smallest, std::hypot(q1.x - q2.x, q1.y - q2.y));
  }
  return smallest;
}

TEST(MaxSumRectangle, MatchesBruteForceOnRandomGrids) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> cell(0, 3);
  for (int trial = 0; trial < 200; ++trial) {
    const int rows = 1 + trial % 7, cols = 1 + (trial / 7) % 8;
    std::vector<double> w(rows * cols);
    for (double& v : w) v = cell(rng) == 0 ? -0.7 : (cell(rng) == 1 ? -0.05 : 1.0);
    double best = 0;
    for (int r0 = 0; r0 < rows; ++r0)
      for (int r1 = r0; r1 < rows; ++r1)
        for (int c0 = 0; c0 < cols; ++c0)
          for (int c1 = c0; c1 < cols; ++c1) {
            double s = 0;
            for (int r = r0; r <= r1; ++r)
              for (int c = c0; c <= c1; ++c) s += w[r * cols + c];
            best = std::max(best, s);
          }
    int r0 = 0, c0 = 0, r1 = 0, c1 = 0;
    const bool found = max_sum_rectangle(w, rows, cols, r0, c0, r1, c1);
    ASSERT_EQ(found, best > 0);
    if (!found) continue;
    double s = 0;
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) s += w[r * cols + c];
    EXPECT_NEAR(s, best, 1e-9) << "trial " << trial;
  }
}

struct RegionCase {
  int camera;
  double height_m, roll_deg, pitch_deg;
};

class RegionAtPose : public ::testing::TestWithParam<RegionCase> {};

TEST_P(RegionAtPose, CoversWhatIsResolvedAndLittleElse) {
  const RegionCase c = GetParam();
  const PerceptionConfig cfg = perception_test::repository_config();
  const CameraModel& cam = cfg.cameras[c.camera];
  BodyPose pose;
  pose.p_ground_body_m = Eigen::Vector3d(0, 0, -c.height_m);
  pose.q_ground_body =
      perception_test::attitude(c.roll_deg * M_PI / 180, c.pitch_deg * M_PI / 180, 0.3);
  const GroundAlignedFrame f =
      make_ground_frame(cam, pose.q_ground_body, c.height_m, cfg.pattern.height_above_ground_m);
  RegionFinder finder;
  const ResolutionRegion region = finder.find(cam, f, cfg.pattern, cfg.detector);
  ASSERT_FALSE(region.rect.empty());
  EXPECT_GT(region.nodes_resolved, 10);
  // Sample the plane: well resolved points (10 % above rho_min) must lie
  // inside; the rectangle must not be much larger than the box around them.
  int resolved = 0, resolved_inside = 0;
  double bx0 = 1e9, bx1 = -1e9, by0 = 1e9, by1 = -1e9, best_px = 0;
  const double range = cfg.detector.max_range_m * 0.9;
  for (double x = -range; x <= range; x += 0.75) {
    for (double y = -range; y <= range; y += 0.75) {
      if (std::hypot(x, y) > range) continue;
      const double px = pattern_px(cam, pose, f, cfg.pattern, x, y);
      best_px = std::max(best_px, px);
      if (px <= 1.1 * cfg.detector.rho_min_px) continue;
      ++resolved;
      resolved_inside += x > region.rect.x0_m && x < region.rect.x1_m && y > region.rect.y0_m &&
                         y < region.rect.y1_m;
      bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y),
      by1 = std::max(by1, y);
    }
  }
  ASSERT_GT(resolved, 20);
  EXPECT_GT(static_cast<double>(resolved_inside) / resolved, 0.95);
  // The finder's margin is half a pattern diameter on each side, plus a ground
  // cell of quantisation; the samples themselves are 0.75 m apart.
  const double margin = cfg.pattern.ring_outer_diameter_m + 0.75;
  const double box = (bx1 - bx0 + 2 * margin) * (by1 - by0 + 2 * margin);
  EXPECT_LT(region.rect.width_m() * region.rect.height_m(), 1.15 * box);
  // The best resolution it reports is one the camera has (sampling is coarse).
  EXPECT_LE(region.max_pattern_px, 1.1 * best_px);
  EXPECT_GE(region.max_pattern_px, 0.8 * best_px);
}

INSTANTIATE_TEST_SUITE_P(Poses, RegionAtPose,
                         ::testing::Values(RegionCase{0, 4, 0, 0}, RegionCase{0, 10, 15, -10},
                                           RegionCase{0, 16, -25, 5}, RegionCase{1, 6, 0, 0},
                                           RegionCase{1, 12, 10, 15}));

TEST(Region, NothingWhenTheCameraLooksAtTheSky) {
  const PerceptionConfig cfg = perception_test::repository_config();
  // Upside down: the bottom camera faces up.
  const Eigen::Quaterniond q = perception_test::attitude(M_PI, 0, 0);
  const GroundAlignedFrame f =
      make_ground_frame(cfg.cameras[0], q, 10, cfg.pattern.height_above_ground_m);
  RegionFinder finder;
  const ResolutionRegion r = finder.find(cfg.cameras[0], f, cfg.pattern, cfg.detector);
  EXPECT_TRUE(r.rect.empty());
  EXPECT_EQ(r.nodes_resolved, 0);
  EXPECT_GT(r.nodes_total, 0);
}

}  // namespace
