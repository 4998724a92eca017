// Detector and target filter together: rendered frames of the pattern driving
// at 15 km/h under a hovering MAV, detections into the world-frame filter.
#include <gtest/gtest.h>

#include <cmath>

#include "autonomy/estimation/estimation_params.hpp"
#include "autonomy/estimation/target_filter.hpp"
#include "autonomy/perception/pattern_detector.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using autonomy::estimation::TargetFilter;

TEST(PerceptionToFilter, VelocityOfAPatternDrivingAtFifteenKmH) {
  const PerceptionConfig cfg = perception_test::repository_config();
  const auto est = autonomy::estimation::load_estimation_params(perception_test::repository_root() +
                                                                "/models/autonomy/estimation.yaml");
  const CameraModel& cam = cfg.cameras[0];
  perception_test::BodyPose pose;
  pose.p_ground_body_m = Eigen::Vector3d(30.0, 10.0, -8.0);
  pose.q_ground_body = perception_test::attitude(0.03, -0.04, 0.5);
  const Eigen::Vector2d v_truth(15.0 / 3.6 * std::cos(0.8), 15.0 / 3.6 * std::sin(0.8));
  const Eigen::Vector2d start = pose.p_ground_body_m.head<2>() - 1.5 * v_truth;
  PatternDetector det(cam, cfg.pattern, cfg.detector);
  TargetFilter filter(est.target);
  const Eigen::Matrix3d R_world_ground = Eigen::Matrix3d::Identity();  // world = ground NED here
  perception_test::RenderOptions ro;
  int detections = 0;
  double t = 0;
  for (int k = 0; k < 11; ++k) {
    t = 0.1 * k;
    const Eigen::Vector2d centre = start + t * v_truth;
    ro.seed = 300 + static_cast<std::uint64_t>(k);
    const cv::Mat image = perception_test::render(
        cam, pose, cfg.pattern, {perception_test::landing_pattern(cfg.pattern, centre, 0.1)}, ro);
    const auto d = det.detect(image, t, pose.q_ground_body, pose.height_m());
    if (!d) continue;
    ++detections;
    filter.update(autonomy::estimation::observation_from_relative(
        d->stamp_s, d->camera_id, d->p_rel_ground_m, pose.p_ground_body_m, R_world_ground,
        d->horizontal_distance_m, est.target));
  }
  EXPECT_EQ(detections, 11);
  const auto e = filter.step(t);
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.p_world_m - (start + t * v_truth)).norm(), 0.1);
  EXPECT_LT((e.v_world_m_s - v_truth).norm(), 0.3) << e.v_world_m_s.transpose();
  EXPECT_EQ(filter.stats().outliers, 0);
}

}  // namespace
