// Both cameras on their own threads, with timestamps and camera ids kept.
#include "autonomy/perception/perception_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;

TEST(PerceptionRunner, BothCamerasDetectOnTheirOwnThreads) {
  const PerceptionConfig cfg = perception_test::repository_config();
  perception_test::BodyPose pose;
  pose.p_ground_body_m = Eigen::Vector3d(0, 0, -7);
  const Eigen::Vector2d centre(5.0, 0.5);  // ahead: in both cameras
  const auto objects = std::vector<perception_test::PlanarObject>{
      perception_test::landing_pattern(cfg.pattern, centre, 0.4)};
  perception_test::RenderOptions ro;
  const cv::Mat bottom = perception_test::render(cfg.cameras[0], pose, cfg.pattern, objects, ro);
  const cv::Mat front = perception_test::render(cfg.cameras[1], pose, cfg.pattern, objects, ro);

  PerceptionRunner runner(cfg);
  const int frames = 4;
  for (int i = 0; i < frames; ++i) {
    ASSERT_TRUE(runner.submit({bottom, 0.025 * i, cfg.cameras[0].id, pose.q_ground_body, 7.0}));
    ASSERT_TRUE(
        runner.submit({front, 0.025 * i + 0.0125, cfg.cameras[1].id, pose.q_ground_body, 7.0}));
    runner.wait_idle();
  }
  EXPECT_FALSE(runner.submit({front, 0, 9, pose.q_ground_body, 7.0}));
  EXPECT_EQ(runner.unknown_camera_frames(), 1);
  std::vector<PatternDetection> dets = runner.take_detections();
  ASSERT_EQ(dets.size(), 2u * frames);
  EXPECT_TRUE(runner.take_detections().empty());
  std::sort(dets.begin(), dets.end(), [](auto& a, auto& b) { return a.stamp_s < b.stamp_s; });
  const Eigen::Vector3d truth(centre.x(), centre.y(), 7.0 - cfg.pattern.height_above_ground_m);
  for (int i = 0; i < 2 * frames; ++i) {
    EXPECT_EQ(dets[i].camera_id, cfg.cameras[i % 2].id);
    EXPECT_DOUBLE_EQ(dets[i].stamp_s, 0.025 * (i / 2) + 0.0125 * (i % 2));
    EXPECT_EQ(dets[i].tracking, i >= 2) << "first frame of each camera is a full detection";
    EXPECT_LT((dets[i].p_rel_ground_m - truth).norm(), 0.02 * truth.norm());
  }
  for (const CameraModel& cam : cfg.cameras) {
    const WorkerStats s = runner.stats(cam.id);
    EXPECT_EQ(s.submitted, frames);
    EXPECT_EQ(s.processed + s.dropped, s.submitted);
    EXPECT_EQ(s.detector.detections, s.processed);
  }
}

TEST(PerceptionRunner, ANewerFrameReplacesOneNotYetStarted) {
  const PerceptionConfig cfg = perception_test::repository_config();
  PerceptionRunner runner(cfg);
  const cv::Mat grey(cfg.cameras[0].height_px(), cfg.cameras[0].width_px(), CV_8UC1,
                     cv::Scalar(120));
  for (int i = 0; i < 20; ++i)
    runner.submit({grey, 0.001 * i, cfg.cameras[0].id, {1, 0, 0, 0}, 8.0});
  runner.wait_idle();
  const WorkerStats s = runner.stats(cfg.cameras[0].id);
  EXPECT_EQ(s.submitted, 20);
  EXPECT_EQ(s.processed + s.dropped, 20);
  EXPECT_GE(s.processed, 1);
  EXPECT_TRUE(runner.take_detections().empty());
}

}  // namespace
