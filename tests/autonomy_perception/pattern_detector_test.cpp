// The detector on synthetic images rendered with OpenCV's projections.
#include "autonomy/perception/pattern_detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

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
  PlanarObject small;  // a crossed circle of half the size
  small.kind = PlanarObject::Kind::kRing;
  small.outer_radius_m = 0.5 * g.outer_radius_m();
  small.width_m = g.line_width_m;
  small.crossed = true;
  small.centre_ned_m = origin + Eigen::Vector2d(-4.0, -3.0);
  out.push_back(small);
  PlanarObject big = small;  // and one of twice the size
  big.outer_radius_m = 2.0 * g.outer_radius_m();
  big.centre_ned_m = origin + Eigen::Vector2d(4.5, 4.0);
  out.push_back(big);
  PlanarObject plain = small;  // a ring of the right size without the cross
  plain.outer_radius_m = g.outer_radius_m();
  plain.crossed = false;
  plain.centre_ned_m = origin + Eigen::Vector2d(-1.0, -6.0);
  out.push_back(plain);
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
