// The autonomy's landing-pattern detector on the rig's rendered images (issue
// "landing-pattern perception": evaluation on rendered images). Both sides are
// built from their own models: the rig renders with models/cameras/*.yaml and
// models/arenas/landing_pattern.yaml, the detector reads
// models/autonomy/perception.yaml. The truth is the scene's geometry: where
// the pattern was placed relative to the MAV. HILRIG_EVAL_DUMP=/tmp/x writes
// each frame's source, bird's-eye and vote images and prints the candidates.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "autonomy/perception/config.hpp"
#include "autonomy/perception/pattern_detector.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/scene.hpp"
#include "rig/render/sensor_effects.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kModels = fs::path(HILRIG_TEST_SOURCE_DIR) / "models";
constexpr double kDeg = std::numbers::pi / 180.0;

// The ground frame of the detector: field x, field -y, down (FRD-like, z down).
const Eigen::Matrix3d kGroundFromWorld = Eigen::Vector3d(1, -1, -1).asDiagonal();

struct Outcome {
  bool detected = false;
  double error_m = 0;  //!< horizontal position error [m]
};

class Evaluator {
 public:
  Evaluator(const std::string& rig_camera, const std::string& perception_camera, double scale)
      : rig_camera_(
            rig::render::load_camera_config(kModels / "cameras" / (rig_camera + ".yaml"), scale)),
        ground_(rig::render::load_ground_appearance(kModels / "render/arena_appearance.yaml")),
        pattern_(rig::render::load_landing_pattern(kModels / "arenas/landing_pattern.yaml")),
        renderer_(rig_camera_, ground_),
        config_(
            autonomy::perception::load_perception_config(kModels / "autonomy/perception.yaml")) {
    for (const auto& c : config_.cameras) {
      if (c.name == perception_camera) model_ = c.scaled(scale);
    }
  }

  // MAV at (0, 0, height) with `yaw`, pattern at `p_pattern_xy` heading `pattern_yaw`.
  Outcome run(double height_m, double yaw_rad, const Eigen::Vector2d& p_pattern_xy,
              std::uint64_t seed) {
    rig::render::Scene scene;
    rig::render::add_landing_vehicle(scene, pattern_, p_pattern_xy, 0.4);
    rig::render::Pose mav;
    mav.p_world_m = {0, 0, height_m};
    mav.q_world_body = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
    rig::render::RadianceImage radiance;
    renderer_.render(scene, mav, radiance);
    rig::render::SensorSimulator sensor(rig_camera_, seed);
    rig::render::Image image;
    rig::render::FrameTruth truth;
    sensor.expose(radiance, image, truth);
    const cv::Mat mat(image.height, image.width, CV_8UC1, image.data.data(),
                      static_cast<std::size_t>(image.stride));
    const Eigen::Matrix3d R_world_flu = mav.q_world_body.toRotationMatrix();
    const Eigen::Matrix3d R_flu_frd = Eigen::Vector3d(1, -1, -1).asDiagonal();
    const Eigen::Quaterniond q_ground_body(kGroundFromWorld * R_world_flu * R_flu_frd);
    autonomy::perception::PatternDetector detector(model_, config_.pattern, config_.detector);
    const auto d = detector.detect(mat.clone(), 0.0, q_ground_body, height_m);
    if (const char* dump = std::getenv("HILRIG_EVAL_DUMP")) {
      const auto& g = detector.debug();
      std::printf(
          "\n[h %.1f p (%.1f %.1f)] rect %.1f %.1f %.1f %.1f scale %.1f px/m votes %zu cands %zu "
          "scores:",
          height_m, p_pattern_xy.x(), p_pattern_xy.y(), g.rect.x0_m, g.rect.y0_m, g.rect.x1_m,
          g.rect.y1_m, g.scale_px_per_m, g.votes, g.candidates.size());
      for (const auto& c : g.candidates) {
        const auto pl = detector.view().to_plane(c.x_px, c.y_px);
        std::printf(" cand px (%.0f %.0f) plane (%.2f %.2f) votes %.0f;", c.x_px, c.y_px, pl.x(),
                    pl.y(), c.votes);
      }
      const Eigen::Vector3d expect =
          kGroundFromWorld * Eigen::Vector3d(p_pattern_xy.x(), p_pattern_xy.y(), 0);
      const auto ex = detector.view().to_pixel(expect.x(), expect.y());
      std::printf(" expected px (%.0f %.0f)", ex.x(), ex.y());
      for (const auto& sc : g.scores)
        std::printf(" %.2f(d %.2f w %.2f)", sc.confidence, sc.dark_hits, sc.white_hits);
      std::printf("\n");
      cv::Mat votes_img = cv::Mat::zeros(detector.view().image.size(), CV_8UC1);
      for (const auto& v : detector.votes()) {
        const int u = static_cast<int>(v.x_px), w = static_cast<int>(v.y_px);
        if (u >= 0 && w >= 0 && u < votes_img.cols && w < votes_img.rows)
          votes_img.at<std::uint8_t>(w, u) = 255;
      }
      cv::imwrite(std::string(dump) + "_votes.png", votes_img);
      const cv::Rect crop(std::max(0, static_cast<int>(ex.x()) - 60),
                          std::max(0, static_cast<int>(ex.y()) - 60), 120, 120);
      const cv::Rect in_image = crop & cv::Rect(0, 0, votes_img.cols, votes_img.rows);
      cv::Mat both;
      cv::hconcat(detector.view().image(in_image), votes_img(in_image), both);
      cv::resize(both, both, {}, 4, 4, cv::INTER_NEAREST);
      cv::imwrite(std::string(dump) + "_crop.png", both);
      cv::imwrite(std::string(dump) + "_src.png", mat);
      cv::imwrite(std::string(dump) + "_bev.png", detector.view().image);
    }
    Outcome o;
    if (!d) return o;
    o.detected = true;
    const Eigen::Vector3d p_world = kGroundFromWorld.transpose() * d->p_rel_ground_m;
    o.error_m = (p_world.head<2>() - p_pattern_xy).norm();
    return o;
  }

 private:
  rig::render::CameraConfig rig_camera_;
  rig::render::GroundAppearance ground_;
  rig::render::LandingPattern pattern_;
  rig::render::Renderer renderer_;
  autonomy::perception::PerceptionConfig config_;
  autonomy::perception::CameraModel model_;
};

// One row of the envelope: the pattern at each distance along `bearing_rad`
// from a MAV at `height_m`; prints '.' for a miss, else the error in cm.
std::vector<Outcome> row(Evaluator& e, double height_m, double bearing_rad,
                         const std::vector<double>& distances_m) {
  std::vector<Outcome> out;
  std::printf("  height %.1f m:", height_m);
  for (double d : distances_m) {
    const Eigen::Vector2d p(d * std::cos(bearing_rad), d * std::sin(bearing_rad));
    out.push_back(e.run(height_m, 0.0, p, 11 + static_cast<std::uint64_t>(d * 10)));
    if (out.back().detected)
      std::printf(" %4.0f m: %3.0f cm", d, out.back().error_m * 100);
    else
      std::printf(" %4.0f m:   miss", d);
  }
  std::printf("\n");
  return out;
}

void expect_all_within(const std::vector<Outcome>& r, double max_error_m) {
  for (std::size_t i = 0; i < r.size(); ++i) {
    EXPECT_TRUE(r[i].detected) << "distance index " << i;
    if (r[i].detected) {
      EXPECT_LT(r[i].error_m, max_error_m) << "distance index " << i;
    }
  }
}

// The MAV at full resolution: the bottom fisheye finds the pattern below and
// beside it from 3 to 8 m height, to centimetres.
TEST(DetectionEnvelope, BottomCameraFindsThePatternBelowAndBeside) {
  Evaluator bottom("landing_bottom", "bottom", 1.0);
  for (double h : {3.0, 4.0, 6.0, 8.0})
    expect_all_within(row(bottom, h, 90 * kDeg, {0, 1, 2, 3, 4}), 0.05);
  expect_all_within(row(bottom, 5.0, -30 * kDeg, {0, 2, 4}), 0.05);
}

// The front camera (pitched 30 deg down) finds it ahead over the range where
// the approach uses it.
TEST(DetectionEnvelope, FrontCameraFindsThePatternAhead) {
  Evaluator front("landing_front", "front", 1.0);
  expect_all_within(row(front, 4.0, 0.0, {2, 4, 6, 8}), 0.1);
  expect_all_within(row(front, 6.0, 0.0, {3, 6, 8, 10}), 0.1);
  expect_all_within(row(front, 8.0, 0.0, {6, 8, 10, 12}), 0.1);
  expect_all_within(row(front, 6.0, 25 * kDeg, {4, 8}), 0.1);
}

// At half resolution (quick runs) the range shrinks with the pixels.
TEST(DetectionEnvelope, HalfResolutionStillFindsItNearby) {
  Evaluator bottom("landing_bottom", "bottom", 0.5);
  Evaluator front("landing_front", "front", 0.5);
  for (double h : {3.0, 4.0, 6.0}) expect_all_within(row(bottom, h, 90 * kDeg, {0, 1, 2}), 0.05);
  for (double h : {4.0, 6.0}) expect_all_within(row(front, h, 0.0, {3, 4}), 0.1);
}

// Sand, field lines and the vehicle without its pattern are not a pattern.
TEST(DetectionEnvelope, NoPatternNoDetection) {
  Evaluator bottom("landing_bottom", "bottom", 1.0);
  Evaluator front("landing_front", "front", 1.0);
  for (double h : {2.5, 4.0, 8.0}) {
    for (const Eigen::Vector2d& p : {Eigen::Vector2d(40, 40), Eigen::Vector2d(-60, 10)}) {
      EXPECT_FALSE(bottom.run(h, 0.3, p, 5).detected) << h;
      EXPECT_FALSE(front.run(h, 0.3, p, 5).detected) << h;
    }
  }
}

}  // namespace
