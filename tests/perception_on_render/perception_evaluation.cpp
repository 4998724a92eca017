// perception_evaluation: the landing-pattern detector of the autonomy on frames
// rendered by the rig (issue "landing-pattern perception", evaluation on
// rendered images). It generates a seeded dataset from the rig's models, runs
// the detector on it and writes a report:
//
//   * pattern frames: the pattern at distances from the camera of 2 to 25 m,
//     attitudes up to 30 deg, random sun, exposure and barometric error, on
//     the figure-eight track among the arena's painted lines. The bottom
//     camera sees it below the MAV (line of sight within 30 deg of the
//     vertical), the front camera anywhere in the central 80 % of its image
//     with the line of sight at least 18 deg below the horizon;
//   * pattern-free frames over the arena with disks, orange objects, the drop
//     box and other MAVs in view;
//   * approaches: the MAV hovering at the search height while the vehicle
//     drives towards it; the first detection's distance (paper: 11.95-17.37 m).
//
// Truth is the scene's geometry. A detection counts as correct when its centre
// is within the pattern's radius of the truth; any other is a false positive.
// Both sides are built from their own models (rig: models/cameras,
// models/arenas, models/render; autonomy: models/autonomy/perception.yaml).
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "autonomy/perception/config.hpp"
#include "autonomy/perception/pattern_detector.hpp"
#include "firmware_bridge/params/parameter_file.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/scene.hpp"
#include "rig/render/sensor_effects.hpp"

namespace {

namespace fs = std::filesystem;
constexpr double kDeg = std::numbers::pi / 180.0;

// The detector's ground frame is NED-like over the field: x, -y, down.
const Eigen::Matrix3d kGroundFromWorld = Eigen::Vector3d(1, -1, -1).asDiagonal();
// Rig bodies are FLU, the autonomy's attitude is FRD.
const Eigen::Matrix3d kFluFromFrd = Eigen::Vector3d(1, -1, -1).asDiagonal();

struct Options {
  fs::path models = fs::path(HILRIG_SOURCE_DIR) / "models";
  fs::path out = "perception_evaluation";
  double camera_scale = 1.0;
  int samples_per_distance = 40;
  int free_frames = 1000;
  int approaches = 20;
  double min_distance_m = 2, max_distance_m = 25;
  double distance_step_m = 1;
  double max_tilt_deg = 30;
  double baro_sigma_m = 0.15;
  double line_width_m = 0;  // 0: as in the models
  std::uint64_t seed = 1;
  int jobs = 1;
  bool dataset = false;
  bool explain = false;
};

enum class Kind { pattern, free, approach };
const char* kind_name(Kind k) {
  return k == Kind::pattern ? "pattern" : k == Kind::free ? "free" : "approach";
}

// Everything that defines one frame, drawn up front from the seed so that the
// result does not depend on the number of jobs.
struct FrameSpec {
  Kind kind = Kind::pattern;
  int camera = 0;    // index into Evaluation::cameras
  int sequence = 0;  // approach number (approach frames)
  int index = 0;     // frame within the approach
  rig::render::Pose mav;
  bool with_pattern = true;
  Eigen::Vector2d p_pattern_world_m{0, 0};
  double pattern_yaw_rad = 0;
  double distance_m = 0;     // camera to pattern centre
  double horizontal_m = 0;   // body origin to pattern centre, horizontally
  double off_axis_deg = 0;   // line of sight from the optical axis
  double off_nadir_deg = 0;  // line of sight from the vertical
  double tilt_deg = 0;
  Eigen::Vector3d sun_world{0, 0, 1};
  double exposure_scale = 1;
  double baro_error_m = 0;
  std::uint64_t sensor_seed = 1;
  std::vector<std::pair<int, Eigen::Vector3d>> distractors;  // kind, position
};

struct FrameResult {
  bool detected = false, correct = false;
  double error_m = 0, confidence = 0;
  int glints = 0;
  double exposure_s = 0;
  double best_score = 0;    // highest overlay confidence of any hypothesis, detected or not
  std::string explanation;  // why a pattern frame was missed (--explain)
};

struct CameraPair {
  std::string rig_name, autonomy_name;
  rig::render::CameraConfig rig;
  autonomy::perception::CameraModel model;
};

double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

// A tilt up to max_tilt (uniform over the spherical cap) about a random horizontal axis,
// after a random yaw.
Eigen::Quaterniond random_attitude(std::mt19937_64& rng, double max_tilt_rad, double yaw_rad,
                                   double* tilt_rad) {
  const double cos_tilt = uniform(rng, std::cos(max_tilt_rad), 1.0);
  const double tilt = std::acos(std::clamp(cos_tilt, -1.0, 1.0));
  const double axis_angle = uniform(rng, 0, 2 * std::numbers::pi);
  const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0);
  *tilt_rad = tilt;
  return Eigen::AngleAxisd(tilt, axis) * Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
}

// The figure-eight track of models/arenas/mbzirc2017.yaml and the vehicle's first speed.
struct Track {
  double radius_m = 20, centre_distance_m = 55, orientation_rad = 0;
  Eigen::Vector2d centre_world_m{0, 0};
  double speed_m_s = 15.0 / 3.6;

  static Track load(const fs::path& path) {
    const auto root = firmware_bridge::params::ParameterNode::load_file(path);
    const auto track = root.child("track");
    Track t;
    t.radius_m = track.number("circle_radius_m");
    t.centre_distance_m = track.number("centre_distance_m");
    t.orientation_rad = track.number("orientation_rad");
    const auto c = track.numbers("centre_world_m", 2);
    t.centre_world_m = {c[0], c[1]};
    t.speed_m_s = root.child("speed_schedule").numbers("speeds_m_s").at(0);
    return t;
  }

  // A point on one of the two circles and the direction of travel there.
  std::pair<Eigen::Vector2d, double> random_point(std::mt19937_64& rng) const {
    const double side = uniform(rng, 0, 1) < 0.5 ? -1 : 1;
    const double a = uniform(rng, 0, 2 * std::numbers::pi);
    const Eigen::Vector2d axis(std::cos(orientation_rad), std::sin(orientation_rad));
    const Eigen::Vector2d circle_centre = centre_world_m + side * 0.5 * centre_distance_m * axis;
    const Eigen::Vector2d p = circle_centre + radius_m * Eigen::Vector2d(std::cos(a), std::sin(a));
    return {p, a + std::numbers::pi / 2};
  }
};

class Evaluation {
 public:
  explicit Evaluation(const Options& o) : opt_(o) {
    ground_ = rig::render::load_ground_appearance(opt_.models / "render/arena_appearance.yaml");
    pattern_ = rig::render::load_landing_pattern(opt_.models / "arenas/landing_pattern.yaml");
    config_ =
        autonomy::perception::load_perception_config(opt_.models / "autonomy/perception.yaml");
    if (opt_.line_width_m > 0) {
      pattern_.line_width_m = opt_.line_width_m;
      config_.pattern.line_width_m = opt_.line_width_m;
    }
    add_camera("landing_bottom", "bottom");
    add_camera("landing_front", "front");
    track_ = Track::load(opt_.models / "arenas/mbzirc2017.yaml");
    search_height_m_ = firmware_bridge::params::ParameterNode::load_file(
                           opt_.models / "autonomy/landing_mission.yaml")
                           .child("landing_mission")
                           .number("search_height_m");
  }

  std::vector<FrameSpec> draw_specs() {
    std::mt19937_64 rng(opt_.seed);
    std::vector<FrameSpec> specs;
    for (int c = 0; c < static_cast<int>(cameras_.size()); ++c) {
      for (double d = opt_.min_distance_m; d <= opt_.max_distance_m + 1e-9;
           d += opt_.distance_step_m) {
        for (int i = 0; i < opt_.samples_per_distance; ++i)
          specs.push_back(draw_pattern_frame(rng, c, d));
      }
      for (int i = 0; i < opt_.free_frames; ++i) specs.push_back(draw_free_frame(rng, c));
    }
    for (int a = 0; a < opt_.approaches; ++a) draw_approach(rng, a, specs);
    return specs;
  }

  const std::vector<CameraPair>& cameras() const { return cameras_; }
  const Options& options() const { return opt_; }
  double pattern_radius_m() const { return pattern_.outer_diameter_m / 2; }
  double line_width_m() const { return pattern_.line_width_m; }
  double pattern_height_m() const { return pattern_.platform_height_m; }
  double search_height_m() const { return search_height_m_; }
  double vehicle_speed_m_s() const { return track_.speed_m_s; }

  // One worker: its own renderers, sensors and detectors.
  class Worker {
   public:
    explicit Worker(const Evaluation& e) : e_(e), ground_(e.ground_) {
      for (const auto& c : e.cameras_) renderers_.emplace_back(c.rig, ground_);
    }

    FrameResult run(const FrameSpec& s, autonomy::perception::PatternDetector& detector,
                    cv::Mat* keep_image) {
      const CameraPair& cam = e_.cameras_[static_cast<std::size_t>(s.camera)];
      rig::render::Scene scene;
      scene.pattern = &e_.pattern_;
      if (s.with_pattern)
        rig::render::add_landing_vehicle(scene, e_.pattern_, s.p_pattern_world_m,
                                         s.pattern_yaw_rad);
      add_distractors(scene, s);
      ground_.lighting.sun_direction_world = s.sun_world;
      rig::render::SensorSimulator sensor(cam.rig, s.sensor_seed);
      sensor.set_state(cam.rig.sensor.exposure_nominal_s * s.exposure_scale, {1, 1, 1});
      rig::render::Image image;
      rig::render::FrameTruth truth;
      const auto exposure = sensor.begin_frame(
          cam.rig.lens.width_px, cam.rig.lens.height_px,
          renderers_[static_cast<std::size_t>(s.camera)].channels(), image, truth);
      renderers_[static_cast<std::size_t>(s.camera)].render(scene, s.mav, exposure, image);
      const cv::Mat mat(image.height, image.width, CV_8UC1, image.data.data(),
                        static_cast<std::size_t>(image.stride));
      if (keep_image) *keep_image = mat.clone();
      const Eigen::Quaterniond q_ground_body(kGroundFromWorld *
                                             s.mav.q_world_body.toRotationMatrix() * kFluFromFrd);
      const double baro_height = s.mav.p_world_m.z() + s.baro_error_m;
      const double stamp = s.index * 0.1;
      const auto d = detector.detect(mat, stamp, q_ground_body, baro_height);
      FrameResult r;
      r.glints = truth.glint_pixels;
      r.exposure_s = truth.exposure_s;
      for (const auto& sc : detector.debug().scores)
        r.best_score = std::max(r.best_score, sc.confidence);
      if (e_.opt_.explain && s.with_pattern && (!d || !d->tracking))
        r.explanation = explain(s, detector);
      if (!d) return r;
      r.detected = true;
      r.confidence = d->confidence;
      const Eigen::Vector3d p_world = kGroundFromWorld.transpose() * d->p_rel_ground_m;
      const Eigen::Vector2d p_xy = s.mav.p_world_m.head<2>() + p_world.head<2>();
      r.error_m = (p_xy - s.p_pattern_world_m).norm();
      r.correct = s.with_pattern && r.error_m <= e_.pattern_radius_m();
      return r;
    }

   private:
    // Where the detector stood on this frame: region, bird's-eye scale, votes, the circle
    // hypotheses and where their cross fit stopped, the overlay scores. With
    // HILRIG_EVAL_DUMP=DIR the bird's-eye image with votes (red) and hypotheses (blue) too.
    std::string explain(const FrameSpec& s,
                        const autonomy::perception::PatternDetector& detector) const {
      const auto& g = detector.debug();
      char buf[256];
      std::snprintf(buf, sizeof buf, "region %s scale %.1f px/m votes %zu hypotheses %zu",
                    g.scale_px_per_m > 0 ? "found" : "none", g.scale_px_per_m, g.votes,
                    g.candidates.size());
      std::string out = buf;
      for (std::size_t k = 0; k < g.candidates.size(); ++k) {
        const auto& c = g.candidates[k];
        std::snprintf(buf, sizeof buf, " [%.0f votes, cross %s %.2f/%.2f]", c.votes,
                      k < g.crosses.size() ? to_string(g.crosses[k].outcome) : "-",
                      k < g.crosses.size() ? g.crosses[k].support[0] : 0.0,
                      k < g.crosses.size() ? g.crosses[k].support[1] : 0.0);
        out += buf;
      }
      for (const auto& sc : g.scores) {
        std::snprintf(buf, sizeof buf, " conf %.2f (%d px, dark %.2f, white %.2f)", sc.confidence,
                      sc.pixels, sc.dark_hits, sc.white_hits);
        out += buf;
      }
      if (const char* dir = std::getenv("HILRIG_EVAL_DUMP")) {
        cv::Mat bev;
        cv::cvtColor(detector.view().image, bev, cv::COLOR_GRAY2BGR);
        for (const auto& v : detector.votes()) {
          const int u = static_cast<int>(v.x_px), w = static_cast<int>(v.y_px);
          if (u >= 0 && w >= 0 && u < bev.cols && w < bev.rows)
            bev.at<cv::Vec3b>(w, u) = {0, 0, 255};
        }
        for (const auto& c : g.candidates)
          cv::circle(bev, {static_cast<int>(c.x_px), static_cast<int>(c.y_px)}, 6, {255, 0, 0}, 2);
        std::snprintf(buf, sizeof buf, "%s/%.0f_%d_%.0f.png", dir, s.distance_m, s.camera,
                      s.off_axis_deg * 100);
        cv::imwrite(buf, bev);
      }
      return out;
    }

    void add_distractors(rig::render::Scene& scene, const FrameSpec& s) const {
      const rig::render::Colour colours[4] = {
          {0.8f, 0.1f, 0.1f}, {0.1f, 0.7f, 0.2f}, {0.1f, 0.2f, 0.8f}, {0.9f, 0.8f, 0.1f}};
      for (const auto& [kind, p] : s.distractors) {
        switch (kind) {
          case 0:
            rig::render::add_disk(scene, p, 0.2, colours[static_cast<int>(p.x() * 7) & 3]);
            break;
          case 1:
            rig::render::add_flat_object(scene, p, p.y(), 2.0, 0.2, {0.95f, 0.45f, 0.05f});
            break;
          case 2:
            rig::render::add_drop_box(scene, p.head<2>(), p.x(), 1.0, 0.4, {0.6f, 0.6f, 0.6f});
            break;
          default:
            rig::render::add_mav(scene, p, 1.0, {0.1f, 0.1f, 0.1f});
            break;
        }
      }
    }

    const Evaluation& e_;
    rig::render::GroundAppearance ground_;  // own copy: the sun changes per frame
    std::vector<rig::render::Renderer> renderers_;
  };

  autonomy::perception::PatternDetector make_detector(int camera) const {
    return autonomy::perception::PatternDetector(cameras_[static_cast<std::size_t>(camera)].model,
                                                 config_.pattern, config_.detector);
  }

 private:
  void add_camera(const std::string& rig_name, const std::string& autonomy_name) {
    CameraPair c;
    c.rig_name = rig_name;
    c.autonomy_name = autonomy_name;
    c.rig = rig::render::load_camera_config(opt_.models / "cameras" / (rig_name + ".yaml"),
                                            opt_.camera_scale);
    bool found = false;
    for (const auto& m : config_.cameras) {
      if (m.name == autonomy_name) {
        c.model = m.scaled(opt_.camera_scale);
        found = true;
      }
    }
    if (!found)
      throw std::runtime_error("models/autonomy/perception.yaml has no camera '" + autonomy_name +
                               "'");
    cameras_.push_back(std::move(c));
  }

  void draw_lighting(std::mt19937_64& rng, FrameSpec& s) const {
    const double elevation = uniform(rng, 30, 80) * kDeg;
    const double azimuth = uniform(rng, 0, 2 * std::numbers::pi);
    s.sun_world = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                   std::sin(elevation)};
    s.exposure_scale = std::exp2(uniform(rng, -1, 1));
    s.baro_error_m = std::clamp(std::normal_distribution<double>(0, opt_.baro_sigma_m)(rng),
                                -3 * opt_.baro_sigma_m, 3 * opt_.baro_sigma_m);
    s.sensor_seed = rng();
  }

  // A line of sight in the world frame for camera `c` at attitude `s.mav`, or nullopt
  // (the caller draws again).
  std::optional<Eigen::Vector3d> draw_line_of_sight(std::mt19937_64& rng, int c,
                                                    const rig::render::Pose& cam) const {
    if (cameras_[static_cast<std::size_t>(c)].autonomy_name == "bottom") {
      // Below the MAV: within 30 deg of the vertical, uniform over the cap.
      const double cos_a = uniform(rng, std::cos(30 * kDeg), 1.0);
      const double sin_a = std::sqrt(1 - cos_a * cos_a);
      const double az = uniform(rng, 0, 2 * std::numbers::pi);
      const Eigen::Vector3d u(sin_a * std::cos(az), sin_a * std::sin(az), -cos_a);
      const Eigen::Vector3d u_cam = cam.q_world_body.conjugate() * u;
      const auto& lens = cameras_[static_cast<std::size_t>(c)].rig.lens;
      const auto px = lens.project(u_cam);
      if (!px || !lens.in_image(*px)) return std::nullopt;
      return u;
    }
    // Front: a pixel in the central 80 % of the image.
    const auto& lens = cameras_[static_cast<std::size_t>(c)].rig.lens;
    const Eigen::Vector2d px(lens.width_px * uniform(rng, 0.1, 0.9),
                             lens.height_px * uniform(rng, 0.1, 0.9));
    const auto ray = lens.unproject(px);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d u = cam.q_world_body * *ray;
    // At least 18 deg below the horizon: the paper's far case (8 m high, 17 m away) is at
    // 20 deg; flatter views foreshorten the pattern below the resolution the detector needs.
    if (u.z() > -std::sin(18 * kDeg)) return std::nullopt;
    return u;
  }

  rig::render::Pose camera_pose(int c, const rig::render::Pose& mav) const {
    return rig::render::camera_pose(cameras_[static_cast<std::size_t>(c)].rig, mav);
  }

  void fill_geometry(int c, FrameSpec& s) const {
    const rig::render::Pose cam = camera_pose(c, s.mav);
    const Eigen::Vector3d p_pattern(s.p_pattern_world_m.x(), s.p_pattern_world_m.y(),
                                    pattern_.platform_height_m);
    const Eigen::Vector3d los = p_pattern - cam.p_world_m;
    s.distance_m = los.norm();
    s.horizontal_m = (s.p_pattern_world_m - s.mav.p_world_m.head<2>()).norm();
    const Eigen::Vector3d u_cam = cam.q_world_body.conjugate() * los.normalized();
    s.off_axis_deg = std::acos(std::clamp(u_cam.z(), -1.0, 1.0)) / kDeg;
    s.off_nadir_deg = std::acos(std::clamp(-los.normalized().z(), -1.0, 1.0)) / kDeg;
  }

  FrameSpec draw_pattern_frame(std::mt19937_64& rng, int c, double distance_m) const {
    for (;;) {
      FrameSpec s;
      s.kind = Kind::pattern;
      s.camera = c;
      double tilt = 0;
      s.mav.q_world_body = random_attitude(rng, opt_.max_tilt_deg * kDeg,
                                           uniform(rng, 0, 2 * std::numbers::pi), &tilt);
      s.tilt_deg = tilt / kDeg;
      const rig::render::Pose cam0 = camera_pose(c, s.mav);  // MAV at the origin
      const auto u = draw_line_of_sight(rng, c, cam0);
      if (!u) continue;
      // Put the MAV where the line of sight meets the pattern plane at the distance.
      const Eigen::Vector3d offset = cam0.p_world_m + distance_m * *u;  // pattern - MAV
      const double mav_height = pattern_.platform_height_m - offset.z();
      if (mav_height < 1.0 || mav_height > 40.0) continue;
      const auto [p_track, heading] = track_.random_point(rng);
      s.p_pattern_world_m = p_track;
      s.pattern_yaw_rad = heading + uniform(rng, -0.3, 0.3);
      s.mav.p_world_m = {p_track.x() - offset.x(), p_track.y() - offset.y(), mav_height};
      draw_lighting(rng, s);
      fill_geometry(c, s);
      return s;
    }
  }

  void draw_distractors(std::mt19937_64& rng, const Eigen::Vector2d& around, double spread_m,
                        FrameSpec& s) const {
    const int n = static_cast<int>(uniform(rng, 2, 7));
    for (int i = 0; i < n; ++i) {
      const int kind = static_cast<int>(uniform(rng, 0, 4));
      const Eigen::Vector2d xy = around + Eigen::Vector2d(uniform(rng, -spread_m, spread_m),
                                                          uniform(rng, -spread_m, spread_m));
      const double z = kind == 3 ? uniform(rng, 2, 10) : kind == 2 ? 0.02 : 0.01;
      s.distractors.emplace_back(kind, Eigen::Vector3d(xy.x(), xy.y(), z));
    }
  }

  FrameSpec draw_free_frame(std::mt19937_64& rng, int c) const {
    FrameSpec s;
    s.kind = Kind::free;
    s.camera = c;
    s.with_pattern = false;
    double tilt = 0;
    s.mav.q_world_body = random_attitude(rng, opt_.max_tilt_deg * kDeg,
                                         uniform(rng, 0, 2 * std::numbers::pi), &tilt);
    s.tilt_deg = tilt / kDeg;
    // Over the track half of the time (its lines are the likeliest false circles).
    Eigen::Vector2d xy(uniform(rng, -45, 45), uniform(rng, -30, 30));
    if (uniform(rng, 0, 1) < 0.5) xy = track_.random_point(rng).first;
    s.mav.p_world_m = {xy.x(), xy.y(), uniform(rng, 2.0, 25.0)};
    // Distractors where the camera looks.
    const rig::render::Pose cam = camera_pose(c, s.mav);
    const Eigen::Vector3d axis = cam.q_world_body * Eigen::Vector3d::UnitZ();
    Eigen::Vector2d look = xy;
    if (axis.z() < -0.1) look += (axis * (cam.p_world_m.z() / -axis.z())).head<2>();
    draw_distractors(rng, look, 6.0, s);
    draw_lighting(rng, s);
    s.distance_m = cam.p_world_m.z();
    return s;
  }

  // The MAV hovers at the search height; the vehicle drives towards it at its speed, passing
  // beside it, from 30 m; one frame per camera every 0.1 s until it is below the MAV.
  void draw_approach(std::mt19937_64& rng, int a, std::vector<FrameSpec>& specs) const {
    const auto [p_mav_xy, unused] = track_.random_point(rng);
    (void)unused;
    const double course = uniform(rng, 0, 2 * std::numbers::pi);  // vehicle's direction
    const Eigen::Vector2d dir(std::cos(course), std::sin(course));
    const Eigen::Vector2d side(-dir.y(), dir.x());
    const double lateral = uniform(rng, -3, 3);
    // The MAV faces the vehicle within +-20 deg (it turns its front camera to it).
    const double yaw = course + std::numbers::pi + uniform(rng, -20, 20) * kDeg;
    double tilt = 0;
    const Eigen::Quaterniond q = random_attitude(rng, 5 * kDeg, yaw, &tilt);
    FrameSpec base;
    base.kind = Kind::approach;
    base.sequence = a;
    base.mav.q_world_body = q;
    base.mav.p_world_m = {p_mav_xy.x(), p_mav_xy.y(), search_height_m_};
    base.tilt_deg = tilt / kDeg;
    draw_lighting(rng, base);
    const double speed = track_.speed_m_s, dt = 0.1;
    int index = 0;
    for (double along = 30.0; along > 0.0; along -= speed * dt, ++index) {
      for (int c = 0; c < static_cast<int>(cameras_.size()); ++c) {
        FrameSpec s = base;
        s.camera = c;
        s.index = index;
        s.p_pattern_world_m = p_mav_xy - along * dir + lateral * side;
        s.pattern_yaw_rad = course;
        s.sensor_seed = base.sensor_seed + static_cast<std::uint64_t>(index * 2 + c);
        fill_geometry(c, s);
        specs.push_back(s);
      }
    }
  }

  Options opt_;
  rig::render::GroundAppearance ground_;
  rig::render::LandingPattern pattern_;
  autonomy::perception::PerceptionConfig config_;
  std::vector<CameraPair> cameras_;
  Track track_;
  double search_height_m_ = 8;
};

struct Row {
  FrameSpec spec;
  FrameResult result;
};

// Runs every frame on `jobs` threads; rows keep the order of the specs.
std::vector<Row> run_all(const Evaluation& e, const std::vector<FrameSpec>& specs) {
  std::vector<Row> rows(specs.size());
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex progress_mutex;
  const fs::path dataset = e.options().out / "dataset";
  auto work = [&] {
    Evaluation::Worker worker(e);
    std::vector<autonomy::perception::PatternDetector> detectors;
    for (int c = 0; c < static_cast<int>(e.cameras().size()); ++c)
      detectors.push_back(e.make_detector(c));
    cv::Mat image;
    for (std::size_t i = next++; i < specs.size(); i = next++) {
      auto& detector = detectors[static_cast<std::size_t>(specs[i].camera)];
      detector.reset();
      rows[i].spec = specs[i];
      rows[i].result = worker.run(specs[i], detector, e.options().dataset ? &image : nullptr);
      if (e.options().dataset) {
        char name[64];
        std::snprintf(name, sizeof name, "%06zu.png", i);
        cv::imwrite((dataset / name).string(), image);
      }
      if (!rows[i].result.explanation.empty() && !rows[i].result.correct) {
        std::lock_guard lock(progress_mutex);
        std::fprintf(stderr, "miss %zu %s d %.1f m off-axis %.0f deg: %s\n", i,
                     e.cameras()[static_cast<std::size_t>(specs[i].camera)].autonomy_name.c_str(),
                     specs[i].distance_m, specs[i].off_axis_deg,
                     rows[i].result.explanation.c_str());
      }
      const std::size_t n = ++done;
      if (n % 200 == 0 || n == specs.size()) {
        std::lock_guard lock(progress_mutex);
        std::fprintf(stderr, "[perception_evaluation] %zu of %zu frames\n", n, specs.size());
      }
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, e.options().jobs); ++j) threads.emplace_back(work);
  for (auto& t : threads) t.join();
  return rows;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const auto hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

void write_csv(const fs::path& path, const Evaluation& e, const std::vector<Row>& rows) {
  std::ofstream f(path);
  f << "frame,kind,camera,sequence,index,distance_m,horizontal_m,height_m,tilt_deg,off_axis_deg,"
       "off_nadir_deg,exposure_s,glint_pixels,baro_error_m,detected,correct,error_m,confidence,"
       "best_score\n";
  char line[512];
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& s = rows[i].spec;
    const auto& r = rows[i].result;
    std::snprintf(
        line, sizeof line,
        "%zu,%s,%s,%d,%d,%.3f,%.3f,%.3f,%.2f,%.2f,%.2f,%.6f,%d,%.3f,%d,%d,%.4f,%.3f,%.3f\n", i,
        kind_name(s.kind), e.cameras()[static_cast<std::size_t>(s.camera)].autonomy_name.c_str(),
        s.sequence, s.index, s.distance_m, s.horizontal_m, s.mav.p_world_m.z(), s.tilt_deg,
        s.off_axis_deg, s.off_nadir_deg, r.exposure_s, r.glints, s.baro_error_m, r.detected,
        r.correct, r.detected ? r.error_m : 0.0, r.confidence, r.best_score);
    f << line;
  }
}

void write_truth(const fs::path& path, const Evaluation& e, const std::vector<Row>& rows) {
  std::ofstream f(path);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& s = rows[i].spec;
    const Eigen::Quaterniond& q = s.mav.q_world_body;
    nlohmann::json j = {
        {"image",
         [&] {
           char name[64];
           std::snprintf(name, sizeof name, "%06zu.png", i);
           return std::string(name);
         }()},
        {"kind", kind_name(s.kind)},
        {"camera", e.cameras()[static_cast<std::size_t>(s.camera)].rig_name},
        {"p_world_mav_m", {s.mav.p_world_m.x(), s.mav.p_world_m.y(), s.mav.p_world_m.z()}},
        {"q_world_body_wxyz", {q.w(), q.x(), q.y(), q.z()}},
        {"pattern_in_scene", s.with_pattern},
        {"p_world_pattern_m", s.with_pattern
                                  ? nlohmann::json{s.p_pattern_world_m.x(), s.p_pattern_world_m.y(),
                                                   e.pattern_height_m()}
                                  : nlohmann::json()},
        {"pattern_yaw_rad", s.with_pattern ? nlohmann::json(s.pattern_yaw_rad) : nlohmann::json()},
        {"sun_direction_world", {s.sun_world.x(), s.sun_world.y(), s.sun_world.z()}},
        {"exposure_s", rows[i].result.exposure_s},
        {"barometric_height_m", s.mav.p_world_m.z() + s.baro_error_m}};
    f << j.dump() << "\n";
  }
}

struct DistanceBin {
  int frames = 0, correct = 0, wrong = 0;
  std::vector<double> error_rel;
};

nlohmann::json summarise(const Evaluation& e, const std::vector<Row>& rows, std::string& md) {
  nlohmann::json out;
  const Options& o = e.options();
  char buf[512];
  md += "# Landing-pattern detection on rendered images\n\n";
  std::snprintf(buf, sizeof buf,
                "Seed %llu, camera scale %.2f, pattern line width %.3f m, %d frames per distance, "
                "attitudes up to %.0f deg, barometric error sigma %.2f m.\n\n",
                static_cast<unsigned long long>(o.seed), o.camera_scale, e.line_width_m(),
                o.samples_per_distance, o.max_tilt_deg, o.baro_sigma_m);
  md += buf;
  for (int c = 0; c < static_cast<int>(e.cameras().size()); ++c) {
    const std::string& name = e.cameras()[static_cast<std::size_t>(c)].autonomy_name;
    std::vector<DistanceBin> bins;
    std::vector<double> bin_distance;
    int free_frames = 0, free_detections = 0;
    for (const auto& row : rows) {
      if (row.spec.camera != c) continue;
      if (row.spec.kind == Kind::free) {
        ++free_frames;
        free_detections += row.result.detected;
        continue;
      }
      if (row.spec.kind != Kind::pattern) continue;
      const int b = static_cast<int>(
          std::lround((row.spec.distance_m - o.min_distance_m) / o.distance_step_m));
      if (b >= static_cast<int>(bins.size())) {
        bins.resize(static_cast<std::size_t>(b) + 1);
        bin_distance.resize(static_cast<std::size_t>(b) + 1);
      }
      auto& bin = bins[static_cast<std::size_t>(b)];
      bin_distance[static_cast<std::size_t>(b)] = o.min_distance_m + b * o.distance_step_m;
      ++bin.frames;
      if (row.result.correct) {
        ++bin.correct;
        bin.error_rel.push_back(row.result.error_m / row.spec.distance_m);
      } else if (row.result.detected) {
        ++bin.wrong;
      }
    }
    md += "## Camera `" + name + "`\n\n";
    md +=
        "| distance m | frames | detected % | wrong | centre error median % of distance | p95 % "
        "|\n|---:|---:|---:|---:|---:|---:|\n";
    nlohmann::json jbins = nlohmann::json::array();
    double rate_to_15 = 1.0;
    std::string below_95_to_15;  // bins up to 15 m under 95 %
    int wrong_total = 0;
    double worst_error_rel = 0;
    for (std::size_t b = 0; b < bins.size(); ++b) {
      const auto& bin = bins[b];
      if (bin.frames == 0) continue;
      const double rate = static_cast<double>(bin.correct) / bin.frames;
      const double med = quantile(bin.error_rel, 0.5), p95 = quantile(bin.error_rel, 0.95);
      std::snprintf(buf, sizeof buf, "| %.0f | %d | %.1f | %d | %.2f | %.2f |\n", bin_distance[b],
                    bin.frames, 100 * rate, bin.wrong, 100 * med, 100 * p95);
      md += buf;
      if (bin_distance[b] <= 15 + 1e-9) {
        rate_to_15 = std::min(rate_to_15, rate);
        if (rate < 0.95) {
          std::snprintf(buf, sizeof buf, "%s%.0f m (%.1f %%)", below_95_to_15.empty() ? "" : ", ",
                        bin_distance[b], 100 * rate);
          below_95_to_15 += buf;
        }
      }
      wrong_total += bin.wrong;
      for (double x : bin.error_rel) worst_error_rel = std::max(worst_error_rel, x);
      jbins.push_back(
          {{"distance_m", bin_distance[b]},
           {"frames", bin.frames},
           {"correct", bin.correct},
           {"wrong", bin.wrong},
           {"detection_rate", rate},
           {"error_rel_median", std::isnan(med) ? nlohmann::json() : nlohmann::json(med)},
           {"error_rel_p95", std::isnan(p95) ? nlohmann::json() : nlohmann::json(p95)}});
    }
    const double fp_per_1000 =
        free_frames > 0 ? 1000.0 * free_detections / free_frames : std::nan("");
    if (!bins.empty()) {
      std::snprintf(buf, sizeof buf,
                    "\nLowest detection rate up to 15 m: %.1f %%; below 95 %% up to 15 m: %s; "
                    "wrong detections in pattern frames: %d; largest centre error %.2f %% of "
                    "the distance.",
                    100 * rate_to_15, below_95_to_15.empty() ? "none" : below_95_to_15.c_str(),
                    wrong_total, 100 * worst_error_rel);
      md += buf;
    }
    std::snprintf(buf, sizeof buf,
                  " Pattern-free frames: %d with %d detections (%.1f per 1000).\n\n", free_frames,
                  free_detections, fp_per_1000);
    md += buf;
    out["cameras"][name] = {{"bins", jbins},
                            {"min_detection_rate_to_15_m", rate_to_15},
                            {"wrong_detections", wrong_total},
                            {"max_error_rel", worst_error_rel},
                            {"free_frames", free_frames},
                            {"free_detections", free_detections},
                            {"false_positives_per_1000", fp_per_1000}};
  }
  // Approaches: the first correct detection by either camera.
  std::vector<double> first_h, first_3d;
  int approaches = 0, wrong = 0;
  nlohmann::json japp = nlohmann::json::array();
  for (int a = 0; a < o.approaches; ++a) {
    std::optional<std::size_t> first;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& row = rows[i];
      if (row.spec.kind != Kind::approach || row.spec.sequence != a) continue;
      wrong += row.result.detected && !row.result.correct;
      if (!first && row.result.correct) first = i;
    }
    ++approaches;
    if (first) {
      const auto& s = rows[*first].spec;
      first_h.push_back(s.horizontal_m);
      first_3d.push_back(s.distance_m);
      japp.push_back({{"approach", a},
                      {"first_detection_horizontal_m", s.horizontal_m},
                      {"first_detection_distance_m", s.distance_m},
                      {"camera", e.cameras()[static_cast<std::size_t>(s.camera)].autonomy_name}});
    } else {
      japp.push_back({{"approach", a}, {"first_detection_horizontal_m", nullptr}});
    }
  }
  std::snprintf(
      buf, sizeof buf,
      "## Approaches (MAV hovering at %.1f m, vehicle driving towards it at %.1f km/h)\n\n",
      e.search_height_m(), 3.6 * e.vehicle_speed_m_s());
  md += buf;
  std::snprintf(buf, sizeof buf,
                "%d approaches, %zu with a detection; first detection at a horizontal distance "
                "of min %.2f / median %.2f / max %.2f m (camera to pattern %.2f / %.2f / %.2f m); "
                "wrong detections %d. Paper: 11.95-17.37 m.\n",
                approaches, first_h.size(), quantile(first_h, 0), quantile(first_h, 0.5),
                quantile(first_h, 1), quantile(first_3d, 0), quantile(first_3d, 0.5),
                quantile(first_3d, 1), wrong);
  md += buf;
  out["approaches"] = {
      {"runs", japp},
      {"count", approaches},
      {"detected", first_h.size()},
      {"wrong_detections", wrong},
      {"first_horizontal_m_min", first_h.empty() ? -1 : quantile(first_h, 0)},
      {"first_horizontal_m_median", first_h.empty() ? -1 : quantile(first_h, 0.5)}};
  out["line_width_m"] = e.line_width_m();
  out["seed"] = o.seed;
  out["camera_scale"] = o.camera_scale;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "Evaluates the autonomy's landing-pattern detector on frames rendered by the rig: "
      "detection rate and centre error by distance, false positives per 1000 pattern-free "
      "frames, first-detection distance on approaches. Writes OUT/report.md, OUT/summary.json, "
      "OUT/frames.csv (and OUT/dataset/ with --dataset); scripts/plot_perception_evaluation.py "
      "draws OUT/detection.png."};
  app.add_option("--models", o.models, "models folder")->check(CLI::ExistingDirectory);
  app.add_option("--out", o.out, "output folder")->capture_default_str();
  app.add_option("--camera-scale", o.camera_scale, "image scale (1 = 1920x1200)")
      ->check(CLI::Range(0.1, 1.0))
      ->capture_default_str();
  app.add_option("--samples", o.samples_per_distance, "pattern frames per distance and camera")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  app.add_option("--free-frames", o.free_frames, "pattern-free frames per camera")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  app.add_option("--approaches", o.approaches, "approach sequences")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--min-distance", o.min_distance_m, "nearest distance [m]")
      ->check(CLI::Range(0.5, 100.0))
      ->capture_default_str();
  app.add_option("--max-distance", o.max_distance_m, "farthest distance [m]")
      ->check(CLI::Range(0.5, 100.0))
      ->capture_default_str();
  app.add_option("--distance-step", o.distance_step_m, "distance step [m]")
      ->check(CLI::Range(0.1, 50.0))
      ->capture_default_str();
  app.add_option("--line-width", o.line_width_m,
                 "override the pattern's line width on both sides [m] (0: the models')")
      ->check(CLI::Range(0.0, 0.5))
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of every random draw")->capture_default_str();
  app.add_option("--jobs", o.jobs, "worker threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_flag("--dataset", o.dataset,
               "also write every frame as PNG with OUT/dataset/truth.jsonl");
  app.add_flag("--explain", o.explain,
               "print the detector's state for every missed pattern frame (stderr)");
  CLI11_PARSE(app, argc, argv);
  if (o.min_distance_m > o.max_distance_m) {
    std::fprintf(stderr, "perception_evaluation: --min-distance is above --max-distance\n");
    return 2;
  }
  try {
    cv::setNumThreads(1);  // one core per job, as on the aircraft's per-camera threads
    fs::create_directories(o.out);
    if (o.dataset) fs::create_directories(o.out / "dataset");
    Evaluation e(o);
    const auto specs = e.draw_specs();
    std::fprintf(stderr, "[perception_evaluation] %zu frames on %d thread(s)\n", specs.size(),
                 o.jobs);
    const auto rows = run_all(e, specs);
    write_csv(o.out / "frames.csv", e, rows);
    if (o.dataset) write_truth(o.out / "dataset/truth.jsonl", e, rows);
    std::string md;
    const auto summary = summarise(e, rows, md);
    std::ofstream(o.out / "summary.json") << summary.dump(2) << "\n";
    std::ofstream(o.out / "report.md") << md;
    std::fputs(md.c_str(), stdout);
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "perception_evaluation: %s\n", ex.what());
    return 1;
  }
}
