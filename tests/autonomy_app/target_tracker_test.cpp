// The target tracker on synthetic frames: a recorded frame sequence (file://)
// of the landing pattern rendered by OpenCV's projection for a MAV flying
// over it, the flight controller's navigation at 100 Hz, and the tracked
// pattern position checked against the scene's geometry in the field frame.
#include "autonomy/app/target_tracker.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <numbers>

#include "autonomy/estimation/estimation_params.hpp"
#include "synthetic_scene.hpp"

namespace autonomy::app {
namespace {

namespace fs = std::filesystem;
using firmware_bridge::field_frame::FieldFrame;

const fs::path kModels = fs::path(HILRIG_TEST_SOURCE_DIR) / "models";

// x east, y north: field (x, y, z) = NED (e, n, -d).
FieldFrame enu_field() {
  return FieldFrame({24.4539, 54.3773, 5.0}, std::numbers::pi / 2);
}

struct Scene {
  perception::PerceptionConfig config = perception_test::repository_config();
  TargetTrackerParams params = TargetTrackerParams::load(kModels / "autonomy/onboard.yaml");
  Eigen::Vector2d pattern_ned_m{3.0, 4.0};              // north, east: field (4, 3)
  Eigen::Vector3d mav_start_ned_m{1.0, 2.0, -8};        // body origin 8 m above the ground
  Eigen::Vector3d mav_velocity_ned_m_s{0.0, 1.0, 0.0};  // 1 m/s east
  Eigen::Quaterniond q_ned_frd = perception_test::attitude(0.02, -0.03, 0.5);
  double t0_s = 10.0;

  Eigen::Vector3d mav_ned_at(double t_s) const {
    return mav_start_ned_m + (t_s - t0_s) * mav_velocity_ned_m_s;
  }
  // What the flight controller broadcasts: field position, z the height above take-off.
  NavigationSample navigation_at(double t_s) const {
    const Eigen::Vector3d p = mav_ned_at(t_s);
    return {t_s, q_ned_frd,
            Eigen::Vector3d(p.y(), p.x(), -p.z() - params.body_origin_above_ground_on_feet_m)};
  }
  Eigen::Vector2d pattern_field_m() const { return {pattern_ned_m.y(), pattern_ned_m.x()}; }
};

// Records `count` bottom-camera frames at 40 Hz from `scene.t0_s`, at half resolution.
fs::path record_frames(const Scene& scene, int count, const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("hilrig_tracker_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  camera_source::FrameRecorder recorder(dir.string());
  const auto camera = scene.config.cameras[0].scaled(0.5);
  const std::vector<perception_test::PlanarObject> objects{
      perception_test::landing_pattern(scene.config.pattern, scene.pattern_ned_m, 0.3)};
  for (int k = 0; k < count; ++k) {
    const double t_s = scene.t0_s + 0.025 * k;
    perception_test::BodyPose pose;
    pose.p_ground_body_m = scene.mav_ned_at(t_s);
    pose.q_ground_body = scene.q_ned_frd;
    perception_test::RenderOptions options;
    options.seed = static_cast<std::uint64_t>(k + 1);
    const cv::Mat image =
        perception_test::render(camera, pose, scene.config.pattern, objects, options);
    camera_source::CameraFrame f;
    f.camera_id = static_cast<std::uint16_t>(camera.id);
    f.sequence = static_cast<std::uint32_t>(k);
    f.timestamp_us = static_cast<std::uint64_t>(std::llround(t_s * 1e6));
    f.width = image.cols;
    f.height = image.rows;
    f.stride = image.cols;
    f.data.assign(image.data, image.data + image.total());
    recorder.write(f);
  }
  return dir;
}

TargetTracker make_tracker(const Scene& scene, const fs::path& frames) {
  return TargetTracker(scene.config,
                       estimation::load_estimation_params(kModels / "autonomy/estimation.yaml"),
                       scene.params, {{"bottom", "file://" + frames.string()}}, enu_field(),
                       /*synchronous=*/true);
}

void add_navigation(TargetTracker& tracker, const Scene& scene, double from_s, double to_s) {
  for (int i = 0; scene.t0_s + from_s + 0.01 * i <= scene.t0_s + to_s + 1e-9; ++i)
    tracker.add_navigation(scene.navigation_at(scene.t0_s + from_s + 0.01 * i));
}

TEST(TargetTracker, TracksThePatternOfSyntheticFramesInTheFieldFrame) {
  const Scene scene;
  const auto frames = record_frames(scene, 6, "track");
  auto tracker = make_tracker(scene, frames);
  add_navigation(tracker, scene, -0.05, 0.2);
  EXPECT_FALSE(tracker.step(scene.t0_s - 0.01));  // no frame exposed yet
  const auto target = tracker.step(scene.t0_s + 0.13);
  ASSERT_TRUE(target);
  EXPECT_TRUE(target->visible);
  EXPECT_NEAR(target->p_world_m[0], scene.pattern_field_m().x(), 0.05);
  EXPECT_NEAR(target->p_world_m[1], scene.pattern_field_m().y(), 0.05);
  EXPECT_NEAR(target->last_seen_s, scene.t0_s + 0.125, 1e-6);
  EXPECT_DOUBLE_EQ(target->pattern_height_m, scene.config.pattern.height_above_ground_m);
  const auto& fused = tracker.last_detections();
  ASSERT_FALSE(fused.empty());
  for (const auto& d : fused) {
    EXPECT_EQ(d.camera_id, scene.config.cameras[0].id);
    EXPECT_LT((d.p_world_m - scene.pattern_field_m()).norm(), 0.05) << "frame at " << d.stamp_s;
  }
  const auto& stats = tracker.stats();
  EXPECT_EQ(stats.frames, 6);
  EXPECT_EQ(stats.frames_bad, 0);
  EXPECT_EQ(stats.frames_no_state, 0);
  EXPECT_EQ(stats.accepted, 6);
  // Later without new frames: predicted on, no longer visible after the timeout.
  const auto later = tracker.step(scene.t0_s + 0.125 + scene.params.visible_timeout_s + 0.05);
  ASSERT_TRUE(later);
  EXPECT_FALSE(later->visible);
  EXPECT_TRUE(tracker.last_detections().empty());
  fs::remove_all(frames);
}

TEST(TargetTracker, SubtractsTheGnssCorrectionInEffectAtEachFrame) {
  const Scene scene;
  const auto frames = record_frames(scene, 4, "correction");
  auto tracker = make_tracker(scene, frames);
  tracker.set_position_correction([](double) { return Eigen::Vector2d(1.0, -2.0); });
  add_navigation(tracker, scene, -0.05, 0.2);
  const auto target = tracker.step(scene.t0_s + 0.08);
  ASSERT_TRUE(target);
  EXPECT_NEAR(target->p_world_m[0], scene.pattern_field_m().x() - 1.0, 0.05);
  EXPECT_NEAR(target->p_world_m[1], scene.pattern_field_m().y() + 2.0, 0.05);
  fs::remove_all(frames);
}

TEST(TargetTracker, FramesWithoutNavigationAreCountedNotGuessed) {
  const Scene scene;
  const auto frames = record_frames(scene, 2, "nostate");
  auto tracker = make_tracker(scene, frames);
  // Broadcasts only from 0.5 s after the frames: farther than nearest_sample_s.
  add_navigation(tracker, scene, 0.5, 0.6);
  EXPECT_FALSE(tracker.step(scene.t0_s + 0.6));
  EXPECT_EQ(tracker.stats().frames, 2);
  EXPECT_EQ(tracker.stats().frames_no_state, 2);
  EXPECT_EQ(tracker.stats().accepted, 0);
  fs::remove_all(frames);
}

}  // namespace
}  // namespace autonomy::app
