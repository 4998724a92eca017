// The detector on synthetic images rendered with OpenCV's projections.
#include "autonomy/perception/pattern_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "autonomy/perception/ground_frame.hpp"
#include "synthetic_scene.hpp"

namespace {

using namespace autonomy::perception;
using perception_test::BodyPose;
using perception_test::PlanarObject;

struct Case {
  const char* name;
  int camera;       // index in the config
  double height_m;  // body above ground
  double roll_deg, pitch_deg, yaw_deg;
  double north_m, east_m;  // pattern relative to the body, horizontally
  double pattern_yaw_deg;
};

class DetectAtKnownPose : public ::testing::TestWithParam<Case> {};

// Distractors on the ground and in the pattern plane. Sizes matter: a crossed
// ring on the ground, seen from height h, looks like one (h - 1.7) / h times as
// large in the pattern plane, so a ring of twice the pattern's size on the
// ground is the pattern itself to any camera at 4 m (a true projective
// ambiguity). The rings here stay out of reach at every height searched
// (0.3 m and 2.0 m radius); the ring without a cross and the cross without a
// ring lie in the pattern plane and have the pattern's own size.
std::vector<PlanarObject> distractors(const PatternGeometry& g, const Eigen::Vector2d& origin) {
  std::vector<PlanarObject> out;
  PlanarObject line;
  line.kind = PlanarObject::Kind::kPaintedLine;
  line.length_m = 12;
  line.width_m = 0.1;
  line.centre_ned_m = origin + Eigen::Vector2d(-3.0, 2.5);
  line.yaw_rad = 0.3;
  out.push_back(line);
  line.centre_ned_m = origin + Eigen::Vector2d(2.0, -4.0);
  line.yaw_rad = 1.9;
  out.push_back(line);
  PlanarObject small;  // a small crossed circle
  small.kind = PlanarObject::Kind::kRing;
  small.outer_radius_m = 0.3;
  small.width_m = g.line_width_m;
  small.crossed = true;
  small.centre_ned_m = origin + Eigen::Vector2d(-4.0, -3.0);
  out.push_back(small);
  PlanarObject big = small;  // and a large one
  big.outer_radius_m = 2.0;
  big.width_m = 0.1;
  big.centre_ned_m = origin + Eigen::Vector2d(5.0, 5.0);
  out.push_back(big);
  PlanarObject plain = small;  // a ring of the right size without the cross
  plain.outer_radius_m = g.outer_radius_m();
  plain.crossed = false;
  plain.plane_height_m = g.height_above_ground_m;
  plain.centre_ned_m = origin + Eigen::Vector2d(-1.0, -5.0);
  out.push_back(plain);
  PlanarObject cross = plain;  // a cross of the right size on a white disk, without the ring
  cross.crossed = true;
  cross.ring = false;
  cross.centre_ned_m = origin + Eigen::Vector2d(2.5, 0.5);
  out.push_back(cross);
  return out;
}

TEST_P(DetectAtKnownPose, CentreWithinTwoPercentOfTheDistance) {
  const Case c = GetParam();
  const PerceptionConfig cfg = perception_test::repository_config();
  const CameraModel& cam = cfg.cameras[c.camera];
  BodyPose pose;
  pose.p_ground_body_m = Eigen::Vector3d(10.0, -5.0, -c.height_m);
  pose.q_ground_body = perception_test::attitude(c.roll_deg * M_PI / 180, c.pitch_deg * M_PI / 180,
                                                 c.yaw_deg * M_PI / 180);
  const Eigen::Vector2d centre(pose.p_ground_body_m.x() + c.north_m,
                               pose.p_ground_body_m.y() + c.east_m);
  std::vector<PlanarObject> objects = distractors(cfg.pattern, centre);
  objects.push_back(
      perception_test::landing_pattern(cfg.pattern, centre, c.pattern_yaw_deg * M_PI / 180));
  perception_test::RenderOptions ro;
  ro.seed = 7;
  const cv::Mat image = perception_test::render(cam, pose, cfg.pattern, objects, ro);

  PatternDetector det(cam, cfg.pattern, cfg.detector);
  const auto d = det.detect(image, 12.5, pose.q_ground_body, pose.height_m());
  const auto& dbg = det.debug();
  // PERCEPTION_TEST_DUMP=folder writes the images for a person to look at.
  if (const char* dump = std::getenv("PERCEPTION_TEST_DUMP")) {
    cv::imwrite(std::string(dump) + "/" + c.name + "_camera.png", image);
    cv::imwrite(std::string(dump) + "/" + c.name + "_birdseye.png", det.view().image);
  }
  ASSERT_TRUE(d.has_value()) << c.name << ": votes " << dbg.votes << ", candidates "
                             << dbg.candidates.size() << ", scores " << dbg.scores.size()
                             << ", birdseye " << det.view().image.size();
  const Eigen::Vector3d truth(c.north_m, c.east_m, c.height_m - cfg.pattern.height_above_ground_m);
  const double distance = (truth - pose.q_ground_body * cam.p_body_camera_m).norm();
  std::cout << c.name << ": error " << (d->p_rel_ground_m - truth).norm() << " m at " << distance
            << " m, confidence " << d->confidence << ", height " << d->camera_height_above_pattern_m
            << " (input " << d->camera_height_input_m << "), birdseye " << det.view().image.size()
            << ", votes " << dbg.votes << ", candidates " << dbg.candidates.size() << "\n";
  EXPECT_LT((d->p_rel_ground_m - truth).norm(), 0.02 * distance)
      << c.name << ": got " << d->p_rel_ground_m.transpose() << ", truth " << truth.transpose();
  EXPECT_EQ(d->stamp_s, 12.5);
  EXPECT_EQ(d->camera_id, cam.id);
  EXPECT_FALSE(d->tracking);
  EXPECT_GE(d->confidence, cfg.detector.min_confidence);
  const double yaw_truth = std::fmod(c.pattern_yaw_deg * M_PI / 180 + 2 * M_PI, 0.5 * M_PI);
  double yaw_err = std::fabs(d->yaw_ground_rad - yaw_truth);
  yaw_err = std::min(yaw_err, 0.5 * M_PI - yaw_err);
  EXPECT_LT(yaw_err, 3.0 * M_PI / 180) << c.name;
  if (d->ring_measured) {
    EXPECT_NEAR(d->camera_height_above_pattern_m, d->camera_height_input_m,
                0.03 * d->camera_height_input_m);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Poses, DetectAtKnownPose,
    ::testing::Values(Case{"bottom_nadir_4m", 0, 4.0, 0, 0, 0, 0.8, -0.5, 10},
                      Case{"bottom_6m_tilted", 0, 6.0, 8, -12, 40, 2.5, 1.5, 33},
                      Case{"bottom_8m_offset", 0, 8.0, -5, 10, -120, -4.0, 3.0, 71},
                      Case{"bottom_10m_steep", 0, 10.0, 20, 15, 200, 1.0, -6.0, 5},
                      Case{"front_6m_ahead", 1, 6.0, 0, -5, 0, 7.0, 1.0, 20},
                      Case{"front_8m_banked", 1, 8.0, 10, 8, 90, -1.5, 9.0, 52}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

}  // namespace

namespace {

perception_test::BodyPose pose_at(double height_m, double roll_deg, double pitch_deg,
                                  double yaw_deg) {
  BodyPose pose;
  pose.p_ground_body_m = Eigen::Vector3d(0, 0, -height_m);
  pose.q_ground_body = perception_test::attitude(roll_deg * M_PI / 180, pitch_deg * M_PI / 180,
                                                 yaw_deg * M_PI / 180);
  return pose;
}

double centre_error(const PatternDetection& d, const BodyPose& pose, const Eigen::Vector2d& centre,
                    const PatternGeometry& g) {
  const Eigen::Vector3d truth(centre.x() - pose.p_ground_body_m.x(),
                              centre.y() - pose.p_ground_body_m.y(),
                              pose.height_m() - g.height_above_ground_m);
  return (d.p_rel_ground_m - truth).norm() / truth.norm();
}

struct FreeCase {
  int camera;
  double height_m, roll_deg, pitch_deg, yaw_deg;
  std::uint64_t seed;
};

TEST(PatternDetector, NoFalsePositiveOnPatternFreeImagesWithDistractors) {
  const PerceptionConfig cfg = perception_test::repository_config();
  const FreeCase cases[] = {{0, 4, 0, 0, 0, 21}, {0, 8, 5, -8, 30, 22},  {0, 12, -10, 5, 100, 23},
                            {1, 6, 0, 0, 0, 24}, {1, 9, 8, -5, -60, 25}, {0, 6, 15, 10, 200, 26}};
  for (const FreeCase& c : cases) {
    const CameraModel& cam = cfg.cameras[c.camera];
    const BodyPose pose = pose_at(c.height_m, c.roll_deg, c.pitch_deg, c.yaw_deg);
    // Distractors around the point the camera looks at.
    const Eigen::Vector3d axis =
        pose.q_ground_body * (cam.R_body_camera * Eigen::Vector3d::UnitZ());
    const double t = (c.height_m - cfg.pattern.height_above_ground_m) / std::max(0.3, axis.z());
    const Eigen::Vector2d look(t * axis.x(), t * axis.y());
    std::vector<PlanarObject> objects = distractors(cfg.pattern, look);
    perception_test::RenderOptions ro;
    ro.seed = c.seed;
    const cv::Mat image = perception_test::render(cam, pose, cfg.pattern, objects, ro);
    PatternDetector det(cam, cfg.pattern, cfg.detector);
    const auto d = det.detect(image, 1.0, pose.q_ground_body, pose.height_m());
    if (const char* dump = std::getenv("PERCEPTION_TEST_DUMP")) {
      cv::imwrite(std::string(dump) + "/free_" + std::to_string(c.seed) + "_birdseye.png",
                  det.view().image);
    }
    EXPECT_FALSE(d.has_value()) << "seed " << c.seed << ": false positive at "
                                << d.value_or(PatternDetection{}).p_rel_ground_m.transpose()
                                << " confidence " << d.value_or(PatternDetection{}).confidence;
    EXPECT_FALSE(det.tracking());
    EXPECT_GT(det.debug().votes, 1000u) << "the distractors and the sand produce votes";
  }
}

TEST(PatternDetector, TracksBeyondTheResolutionRegionAndFallsBackWhenLost) {
  PerceptionConfig cfg = perception_test::repository_config();
  // A demanding rho_min shrinks the full-detection region to about 5 m around
  // the nadir at this height; tracking must follow the pattern further out.
  cfg.detector.rho_min_px = 45;
  const CameraModel& cam = cfg.cameras[0];
  const BodyPose pose = pose_at(8.0, 0, 0, 0);
  PatternDetector det(cam, cfg.pattern, cfg.detector);
  perception_test::RenderOptions ro;
  int frame = 0;
  Eigen::Vector2d centre(1.0, 0.5);
  for (; centre.x() <= 7.01; centre.x() += 0.5, ++frame) {
    ro.seed = 100 + static_cast<std::uint64_t>(frame);
    const cv::Mat image = perception_test::render(
        cam, pose, cfg.pattern, {perception_test::landing_pattern(cfg.pattern, centre, 0.2)}, ro);
    const auto d = det.detect(image, 0.025 * frame, pose.q_ground_body, pose.height_m());
    ASSERT_TRUE(d.has_value()) << "frame " << frame << " at " << centre.transpose();
    EXPECT_EQ(d->tracking, frame > 0) << "frame " << frame;
    EXPECT_LT(centre_error(*d, pose, centre, cfg.pattern), 0.02) << "frame " << frame;
    EXPECT_TRUE(det.tracking());
    if (frame > 0) {
      EXPECT_LT(det.view().image.total(), 100000u) << "only a window is searched";
    }
  }
  centre.x() -= 0.5;
  // From scratch, the same frame is not searched where the pattern is.
  {
    const cv::Mat image = perception_test::render(
        cam, pose, cfg.pattern, {perception_test::landing_pattern(cfg.pattern, centre, 0.2)}, ro);
    PatternDetector fresh(cam, cfg.pattern, cfg.detector);
    EXPECT_FALSE(fresh.detect(image, 0.0, pose.q_ground_body, pose.height_m()).has_value());
    const PlaneRect& r = fresh.debug().rect;
    EXPECT_FALSE(r.empty());
    const Eigen::Vector2d c =
        make_ground_frame(cam, pose.q_ground_body, pose.height_m(),
                          cfg.pattern.height_above_ground_m)
            .from_ground_relative(Eigen::Vector3d(
                centre.x(), centre.y(), pose.height_m() - cfg.pattern.height_above_ground_m));
    EXPECT_FALSE(c.x() > r.x0_m && c.x() < r.x1_m && c.y() > r.y0_m && c.y() < r.y1_m)
        << "pattern outside the full-detection region";
  }
  // The pattern leaves: after track_max_misses frames the detector searches fully again.
  const cv::Mat empty = perception_test::render(cam, pose, cfg.pattern, {}, ro);
  for (int i = 0; i < cfg.detector.track_max_misses; ++i) {
    EXPECT_TRUE(det.tracking());
    EXPECT_FALSE(det.detect(empty, 1.0 + i, pose.q_ground_body, pose.height_m()).has_value());
  }
  EXPECT_FALSE(det.tracking());
  EXPECT_EQ(det.stats().track_losses, 1);
  EXPECT_GT(det.stats().tracking_frames, 10);
}

TEST(PatternDetector, DetectsTheShadedPatternOnBrightSand) {
  const PerceptionConfig cfg = perception_test::repository_config();
  // The platform in shade (about half as bright, white 117, black 15) on sand
  // brighter than it: the quantile thresholds adapt, no fixed grey level exists.
  for (int camera : {0, 1}) {
    const CameraModel& cam = cfg.cameras[camera];
    const BodyPose pose = pose_at(7.0, 4, -6, 20);
    const Eigen::Vector2d centre =
        camera == 0 ? Eigen::Vector2d(2.0, -1.0) : Eigen::Vector2d(8.0, 3.5);
    perception_test::RenderOptions ro;
    ro.seed = 77;
    ro.object_gain = 0.5;
    ro.sand_mean = 170;
    ro.sand_contrast = 35;
    const cv::Mat image = perception_test::render(
        cam, pose, cfg.pattern, {perception_test::landing_pattern(cfg.pattern, centre, 0.7)}, ro);
    PatternDetector det(cam, cfg.pattern, cfg.detector);
    const auto d = det.detect(image, 0.0, pose.q_ground_body, pose.height_m());
    ASSERT_TRUE(d.has_value()) << cam.name;
    EXPECT_LT(centre_error(*d, pose, centre, cfg.pattern), 0.02) << cam.name;
  }
}

TEST(PatternDetector, BadInputIsCountedAndAnsweredWithNothing) {
  const PerceptionConfig cfg = perception_test::repository_config();
  const CameraModel& cam = cfg.cameras[0];
  PatternDetector det(cam, cfg.pattern, cfg.detector);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const cv::Mat good(cam.height_px(), cam.width_px(), CV_8UC1, cv::Scalar(128));
  EXPECT_FALSE(det.detect(cv::Mat(), 0, q, 8).has_value());
  EXPECT_FALSE(det.detect(cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), 0, q, 8).has_value());
  EXPECT_FALSE(det.detect(cv::Mat(cam.height_px(), cam.width_px(), CV_8UC3), 0, q, 8).has_value());
  EXPECT_FALSE(det.detect(good, 0, Eigen::Quaterniond(NAN, 0, 0, 0), 8).has_value());
  EXPECT_FALSE(det.detect(good, 0, Eigen::Quaterniond(0, 0, 0, 0), 8).has_value());
  EXPECT_FALSE(det.detect(good, 0, q, NAN).has_value());
  EXPECT_FALSE(det.detect(good, NAN, q, 8).has_value());
  EXPECT_EQ(det.stats().bad_inputs, 7);
  // Camera at the pattern plane: nothing to see, counted apart.
  EXPECT_FALSE(det.detect(good, 0, q, cfg.pattern.height_above_ground_m).has_value());
  EXPECT_EQ(det.stats().too_low, 1);
  // A uniform image: a region, but no votes and no detection.
  EXPECT_FALSE(det.detect(good, 0, q, 8).has_value());
  EXPECT_EQ(det.debug().votes, 0u);
  EXPECT_EQ(det.stats().frames, 9);
}

}  // namespace
