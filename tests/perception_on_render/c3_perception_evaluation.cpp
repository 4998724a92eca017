// c3_perception_evaluation: the autonomy's Challenge 3 perception (coloured
// disks, orange objects, the drop box) on frames the rig renders for the
// picking MAV's colour camera (docs/perception.md, "Challenge 3 evaluation").
//
// Seeded frames of three kinds, truth from the scene's geometry:
//   * object frames: the MAV at 2-8 m, tilted up to --max-tilt-deg, one disk of
//     each colour (some on bases) and sometimes an orange object in view, among
//     the arena's painted lines and markings, glints, its own and another MAV's
//     shadow, another MAV below it;
//   * object-free frames: the same without disks (orange objects, the drop box,
//     other MAVs and shadows stay as distractors);
//   * box frames: the MAV at 8 m over the drop box (random yaw, wall and floor
//     colours) with clutter.
// A detection matches a truth object of its kind within --match-radius (disks)
// or half the object's length (orange objects); a match of another colour is a
// confusion, a detection matching nothing is a false positive.
//
// --training-set DIR renders a few other frames and writes them with a marks
// file (rectangles around the disks, polygons around the orange objects, as a
// person marks them on site) for train_colours. --dataset writes every
// evaluation frame as PNG with the detect requests and the in-process answers.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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

#include "autonomy/perception/drop_box_detector.hpp"
#include "autonomy/perception/object_detector.hpp"
#include "autonomy/perception_tool/camera_catalogue.hpp"
#include "rig/render/camera_config.hpp"
#include "rig/render/renderer.hpp"
#include "rig/render/scene.hpp"
#include "rig/render/sensor_effects.hpp"
#include "rig/render/treasure_hunt.hpp"

namespace {

namespace fs = std::filesystem;
namespace ap = autonomy::perception;
namespace rr = rig::render;
using nlohmann::json;
constexpr double kDeg = std::numbers::pi / 180.0;
const Eigen::Matrix3d kGroundFromWorld = Eigen::Vector3d(1, -1, -1).asDiagonal();
const Eigen::Matrix3d kFluFromFrd = Eigen::Vector3d(1, -1, -1).asDiagonal();
const char* const kCamera = "picking_colour";
const char* const kDiskColourNames[4] = {"red", "green", "blue", "yellow"};
// Drop-box colours the evaluation draws from (the box's colour is a scenario's choice):
// grey, white, dark blue, wood, black, red.
const rr::Colour kBoxColours[] = {{0.6f, 0.6f, 0.65f},  {0.85f, 0.85f, 0.85f}, {0.1f, 0.15f, 0.45f},
                                  {0.55f, 0.4f, 0.25f}, {0.07f, 0.07f, 0.07f}, {0.7f, 0.12f, 0.1f}};
constexpr int kBoxColourCount = sizeof kBoxColours / sizeof kBoxColours[0];

struct Options {
  fs::path models = fs::path(HILRIG_SOURCE_DIR) / "models";
  fs::path out = "c3_perception_evaluation";
  fs::path prototypes;  // empty: the one object_perception.yaml names
  double camera_scale = 1.0;
  int samples_per_height = 30;
  double min_height_m = 2, max_height_m = 8;
  int free_frames = 1000;
  int box_frames = 100;
  double box_height_m = 8;
  double max_tilt_deg = 8;
  double height_sigma_m = 0.05;
  double match_radius_m = 0.15;
  std::uint64_t seed = 1;
  int jobs = 1;
  bool dataset = false;
  bool explain = false;
  bool box_only = false;
  fs::path training_set;
  int training_images = 6;
};

enum class Kind { objects, free, box };
const char* kind_name(Kind k) {
  return k == Kind::objects ? "objects" : k == Kind::free ? "free" : "box";
}

struct TruthObject {
  ap::ObjectKind kind = ap::ObjectKind::disk;
  std::string colour;
  Eigen::Vector3d p_top_world_m{0, 0, 0};  // centre of the top face
  double yaw_rad = 0;
  bool on_base = false;
  bool in_view = false;  // wholly inside the image and not hidden
};

struct TruthBox {
  Eigen::Vector2d p_world_m{0, 0};
  double yaw_rad = 0, size_x_m = 1, size_y_m = 1;
  int wall_colour = 0, floor_colour = 0;
  bool in_view = false;
  std::array<Eigen::Vector3d, 4> rim_world_m;
};

struct FrameSpec {
  Kind kind = Kind::objects;
  int index = 0;
  rr::Pose mav;
  double height_m = 0;  // body origin above the ground
  double tilt_deg = 0;
  Eigen::Vector3d sun_world{0, 0, 1};
  double exposure_scale = 1;
  std::array<double, 3> white_balance{1, 1, 1};
  double height_error_m = 0;
  std::uint64_t sensor_seed = 1;
  std::vector<TruthObject> objects;
  std::optional<TruthBox> box;
  std::vector<Eigen::Vector3d> other_mavs;
};

struct Match {
  std::string truth_colour, detected_colour;
  double error_m = 0;
};

struct FrameResult {
  std::vector<int> detected;            // per truth object: index of the detection, -1
  std::vector<double> errors_m;         // per truth object (detected ones)
  std::vector<std::string> confusions;  // "truth->detected"
  int false_positives = 0;
  std::vector<std::string> false_positive_what;
  bool box_detected = false;
  double box_corner_error_m = 0, box_corner_mean_m = 0;
  //! Per truth side (rim corner j to j + 1): the found side's mean distance outside it [m].
  std::array<double, 4> box_side_out_m{};
  json answer;  // the detections as `detect` writes them
  std::vector<std::string> explanations;
  double detect_ms = 0;
};

double uniform(std::mt19937_64& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

Eigen::Quaterniond random_attitude(std::mt19937_64& rng, double max_tilt_rad, double* tilt_rad) {
  const double cos_tilt = uniform(rng, std::cos(max_tilt_rad), 1.0);
  const double tilt = std::acos(std::clamp(cos_tilt, -1.0, 1.0));
  const double axis_angle = uniform(rng, 0, 2 * std::numbers::pi);
  const Eigen::Vector3d axis(std::cos(axis_angle), std::sin(axis_angle), 0);
  *tilt_rad = tilt;
  return Eigen::AngleAxisd(tilt, axis) *
         Eigen::AngleAxisd(uniform(rng, 0, 2 * std::numbers::pi), Eigen::Vector3d::UnitZ());
}

class Evaluation {
 public:
  explicit Evaluation(const Options& o) : opt_(o) {
    ground_ = rr::load_ground_appearance(opt_.models / "render/arena_appearance.yaml");
    look_ = rr::load_treasure_hunt_look(opt_.models / "render/treasure_hunt_scene.yaml");
    rig_camera_ = rr::load_camera_config(opt_.models / "cameras" / (std::string(kCamera) + ".yaml"),
                                         opt_.camera_scale);
    autonomy::perception_tool::CameraCatalogue catalogue(opt_.models);
    model_ = catalogue.get(kCamera).model;
    if (opt_.camera_scale != 1.0) model_ = model_.scaled(opt_.camera_scale);
    // Writing a training set needs no detector (and no trained colours yet).
    if (opt_.training_set.empty()) {
      objects_cfg_ =
          ap::load_object_perception_config(opt_.models / "autonomy/object_perception.yaml");
      if (!opt_.prototypes.empty()) objects_cfg_.colours = ap::load_colour_model(opt_.prototypes);
      if (opt_.box_frames > 0)
        box_cfg_ = ap::load_drop_box_config(opt_.models / "autonomy/drop_box.yaml");
    }
    for (const auto& m : ground_.markings) marking_points_.push_back(m.a_world_m);
  }

  const Options& options() const { return opt_; }
  const rr::TreasureHuntLook& look() const { return look_; }

  std::vector<FrameSpec> draw_specs(std::uint64_t seed, bool training) const {
    std::mt19937_64 rng(seed);
    std::vector<FrameSpec> specs;
    if (training) {
      for (int i = 0; i < opt_.training_images; ++i)
        specs.push_back(draw_frame(rng, Kind::objects, uniform(rng, 3.0, 5.0), true));
    } else {
      for (double h = opt_.min_height_m; h <= opt_.max_height_m + 1e-9; h += 1.0)
        for (int i = 0; i < opt_.samples_per_height; ++i)
          specs.push_back(draw_frame(
              rng, Kind::objects,
              h + uniform(rng, -0.5, 0.5) * (h > opt_.min_height_m && h < opt_.max_height_m),
              false));
      for (int i = 0; i < opt_.free_frames; ++i)
        specs.push_back(
            draw_frame(rng, Kind::free, uniform(rng, opt_.min_height_m, opt_.max_height_m), false));
      for (int i = 0; i < opt_.box_frames; ++i)
        specs.push_back(draw_frame(rng, Kind::box, opt_.box_height_m, false));
    }
    for (std::size_t i = 0; i < specs.size(); ++i) specs[i].index = static_cast<int>(i);
    return specs;
  }

  // One worker: its own renderer and detectors.
  class Worker {
   public:
    explicit Worker(const Evaluation& e)
        : e_(e), ground_(e.ground_), renderer_(e.rig_camera_, ground_) {
      if (e.opt_.training_set.empty()) {
        objects_.emplace(e.model_, e.objects_cfg_);
        objects_->set_explain(e.opt_.explain);
        if (e.opt_.box_frames > 0) box_.emplace(e.model_, e.box_cfg_);
      }
    }

    // Renders the frame; `labels` receives the label image.
    cv::Mat render(const FrameSpec& s, std::vector<rr::Label>* labels) {
      rr::Scene scene;
      e_.build_scene(s, scene);
      ground_.lighting.sun_direction_world = s.sun_world;
      rr::SensorSimulator sensor(e_.rig_camera_, s.sensor_seed);
      sensor.set_state(e_.rig_camera_.sensor.exposure_nominal_s * s.exposure_scale,
                       s.white_balance);
      rr::Image image;
      rr::FrameTruth truth;
      const auto exposure = sensor.begin_frame(e_.rig_camera_.lens.width_px,
                                               e_.rig_camera_.lens.height_px, 3, image, truth);
      renderer_.render(scene, s.mav, exposure, image, labels);
      return cv::Mat(image.height, image.width, CV_8UC3, image.data.data(),
                     static_cast<std::size_t>(image.stride))
          .clone();
    }

    FrameResult run(FrameSpec& s, cv::Mat* keep_image) {
      std::vector<rr::Label> labels;
      const cv::Mat rgb = render(s, &labels);
      if (keep_image) *keep_image = rgb;
      e_.mark_visibility(s, labels);
      const Eigen::Quaterniond q = e_.q_ground_body(s);
      const double h = s.height_m + s.height_error_m;
      FrameResult r;
      const auto t0 = std::chrono::steady_clock::now();
      if (s.kind == Kind::box) {
        const auto d = box_->detect(rgb, q, h);
        if (e_.opt_.explain && s.box && s.box->in_view) {
          r.explanations = e_.explain_box(s, *box_);
          // The bird's-eye image the finder searched, for a look at the worst frames.
          char name[64];
          std::snprintf(name, sizeof name, "box_view_%05d.png", s.index);
          cv::Mat bgr;
          cv::cvtColor(box_->view().image, bgr, cv::COLOR_RGB2BGR);
          cv::imwrite((e_.opt_.out / name).string(), bgr);
        }
        r.answer = json::array();
        if (d) {
          r.answer.push_back(e_.box_answer(*d));
          if (s.box && s.box->in_view)
            e_.score_box(s, *d, r);
          else
            ++r.false_positives;
        }
      } else {
        objects_->stop_tracking();
        const ap::ObjectFrameResult found = objects_->detect(rgb, q, h);
        r.answer = json::array();
        for (const auto& d : found.detections) r.answer.push_back(e_.object_answer(d));
        r.explanations = found.explanations;
        e_.score_objects(s, found.detections, r);
      }
      r.detect_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }

   private:
    const Evaluation& e_;
    rr::GroundAppearance ground_;  // own copy: the sun changes per frame
    rr::Renderer renderer_;
    std::optional<ap::ObjectDetector> objects_;
    std::optional<ap::DropBoxDetector> box_;
  };

  Eigen::Quaterniond q_ground_body(const FrameSpec& s) const {
    return Eigen::Quaterniond(kGroundFromWorld * s.mav.q_world_body.toRotationMatrix() *
                              kFluFromFrd);
  }

  json request(const FrameSpec& s, const std::string& image) const {
    const Eigen::Quaterniond q = q_ground_body(s);
    return {{"id", s.index},
            {"image", image},
            {"camera", kCamera},
            {"detector", s.kind == Kind::box ? "drop_box" : "objects"},
            {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}},
            {"height_m", s.height_m + s.height_error_m}};
  }

  json object_answer(const ap::ObjectDetection& d) const {
    return {{"kind", ap::object_kind_name(d.kind)},
            {"colour", d.colour},
            {"center_px", {d.center_px.x, d.center_px.y}},
            {"relative_ned_m", {d.p_rel_ground_m.x(), d.p_rel_ground_m.y(), d.p_rel_ground_m.z()}},
            {"score", d.score}};
  }

  json box_answer(const ap::DropBoxDetection& d) const {
    json corners = json::array();
    for (const auto& c : d.corners_rel_ground_m) corners.push_back({c.x(), c.y(), c.z()});
    return {{"kind", "drop_box"},
            {"center_px", {d.center_px.x, d.center_px.y}},
            {"relative_ned_m", {d.p_rel_ground_m.x(), d.p_rel_ground_m.y(), d.p_rel_ground_m.z()}},
            {"corners_relative_ned_m", corners},
            {"score", d.score}};
  }

  // The marks a person would draw on a training frame: the bounding rectangle of each
  // visible disk's outline, a polygon around each orange object.
  json training_marks(const FrameSpec& s) const {
    json objects = json::array();
    const rr::Pose cam = rr::camera_pose(rig_camera_, s.mav);
    for (const TruthObject& o : s.objects) {
      if (!o.in_view) continue;
      std::vector<cv::Point2d> px;
      const int n = o.kind == ap::ObjectKind::disk ? 24 : 4;
      for (int i = 0; i < n; ++i) {
        Eigen::Vector3d p = o.p_top_world_m;
        if (o.kind == ap::ObjectKind::disk) {
          const double a = 2 * std::numbers::pi * i / n;
          p += Eigen::Vector3d(std::cos(a), std::sin(a), 0) * look_.disk_diameter_m / 2;
        } else {
          const double sx = (i == 0 || i == 3) ? -1 : 1, sy = i < 2 ? -1 : 1;
          const Eigen::Vector2d d =
              Eigen::Rotation2Dd(o.yaw_rad) *
              Eigen::Vector2d(sx * look_.orange_length_m / 2, sy * look_.orange_width_m / 2);
          p += Eigen::Vector3d(d.x(), d.y(), 0);
        }
        const auto uv =
            rig_camera_.lens.project(cam.q_world_body.conjugate() * (p - cam.p_world_m));
        if (!uv) return json();
        px.emplace_back(uv->x(), uv->y());
      }
      json mark = {{"colour", o.colour}, {"kind", ap::object_kind_name(o.kind)}};
      if (o.kind == ap::ObjectKind::disk) {
        double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
        for (const auto& p : px) {
          u0 = std::min(u0, p.x), v0 = std::min(v0, p.y), u1 = std::max(u1, p.x),
          v1 = std::max(v1, p.y);
        }
        mark["rect"] = {std::round(u0), std::round(v0), std::round(u1 - u0 + 1),
                        std::round(v1 - v0 + 1)};
      } else {
        // A person marks inside the outline: shrink towards the centre.
        cv::Point2d c(0, 0);
        for (const auto& p : px) c += p * 0.25;
        json poly = json::array();
        for (const auto& p : px)
          poly.push_back(
              {std::round(c.x + 0.8 * (p.x - c.x)), std::round(c.y + 0.8 * (p.y - c.y))});
        mark["polygon"] = poly;
      }
      objects.push_back(mark);
    }
    return objects;
  }

 private:
  // The ground point seen at a random pixel of the central `share` of the image.
  std::optional<Eigen::Vector2d> random_ground_point(std::mt19937_64& rng, const rr::Pose& mav,
                                                     double share) const {
    const rr::Pose cam = rr::camera_pose(rig_camera_, mav);
    const auto& lens = rig_camera_.lens;
    const Eigen::Vector2d px(lens.width_px * uniform(rng, 0.5 - share / 2, 0.5 + share / 2),
                             lens.height_px * uniform(rng, 0.5 - share / 2, 0.5 + share / 2));
    const auto ray = lens.unproject(px);
    if (!ray) return std::nullopt;
    const Eigen::Vector3d u = cam.q_world_body * *ray;
    if (u.z() > -0.2) return std::nullopt;
    const double t = -cam.p_world_m.z() / u.z();
    return (cam.p_world_m + t * u).head<2>();
  }

  bool far_from(const std::vector<Eigen::Vector2d>& taken, const Eigen::Vector2d& p,
                double d) const {
    return std::all_of(taken.begin(), taken.end(),
                       [&](const Eigen::Vector2d& q) { return (q - p).norm() >= d; });
  }

  // Training frames are taken with a high sun, so the MAV's own shadow is in view.
  void draw_lighting(std::mt19937_64& rng, FrameSpec& s, bool training) const {
    const double elevation = (training ? uniform(rng, 68, 84) : uniform(rng, 35, 80)) * kDeg;
    const double azimuth = uniform(rng, 0, 2 * std::numbers::pi);
    s.sun_world = {std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                   std::sin(elevation)};
    s.exposure_scale = std::exp2(uniform(rng, -0.7, 0.7));
    // Auto white balance off by up to 10 % per channel against green.
    s.white_balance = {std::exp(uniform(rng, -0.1, 0.1)), 1.0, std::exp(uniform(rng, -0.1, 0.1))};
    s.height_error_m = std::clamp(std::normal_distribution<double>(0, opt_.height_sigma_m)(rng),
                                  -3 * opt_.height_sigma_m, 3 * opt_.height_sigma_m);
    s.sensor_seed = rng();
  }

  FrameSpec draw_frame(std::mt19937_64& rng, Kind kind, double height_m, bool training) const {
    FrameSpec s;
    s.kind = kind;
    s.height_m = height_m;
    double tilt = 0;
    s.mav.q_world_body = random_attitude(rng, opt_.max_tilt_deg * kDeg, &tilt);
    s.tilt_deg = tilt / kDeg;
    // Half the frames over painted lines or markings, the others anywhere in the arena.
    Eigen::Vector2d xy(uniform(rng, -40, 40), uniform(rng, -25, 25));
    if (!marking_points_.empty() && uniform(rng, 0, 1) < 0.5)
      xy = marking_points_[std::uniform_int_distribution<std::size_t>(
               0, marking_points_.size() - 1)(rng)] +
           Eigen::Vector2d(uniform(rng, -3, 3), uniform(rng, -3, 3));
    s.mav.p_world_m = Eigen::Vector3d(xy.x(), xy.y(), height_m);
    draw_lighting(rng, s, training);
    std::vector<Eigen::Vector2d> taken;
    auto place = [&](double share, double spacing) -> std::optional<Eigen::Vector2d> {
      for (int attempt = 0; attempt < 50; ++attempt) {
        const auto p = random_ground_point(rng, s.mav, share);
        if (p && far_from(taken, *p, spacing)) {
          taken.push_back(*p);
          return p;
        }
      }
      return std::nullopt;
    };
    if (kind == Kind::box) {
      TruthBox b;
      const auto p = place(0.5, 2.0);
      b.p_world_m = p.value_or(xy);
      b.yaw_rad = uniform(rng, 0, std::numbers::pi);
      b.size_x_m = look_.drop_box_size_x_m;
      b.size_y_m = look_.drop_box_size_y_m;
      b.wall_colour = std::uniform_int_distribution<int>(0, kBoxColourCount - 1)(rng);
      b.floor_colour = std::uniform_int_distribution<int>(0, kBoxColourCount - 1)(rng);
      for (int i = 0; i < 4; ++i) {
        const double sx = (i == 0 || i == 3) ? -1 : 1, sy = i < 2 ? -1 : 1;
        const Eigen::Vector2d d = Eigen::Rotation2Dd(b.yaw_rad) *
                                  Eigen::Vector2d(sx * b.size_x_m / 2, sy * b.size_y_m / 2);
        b.rim_world_m[i] = Eigen::Vector3d(b.p_world_m.x() + d.x(), b.p_world_m.y() + d.y(),
                                           look_.drop_box_wall_height_m);
      }
      s.box = b;
    }
    // Orange objects: in object frames and as distractors elsewhere.
    if (training || uniform(rng, 0, 1) < (kind == Kind::box ? 0.3 : 0.4)) {
      if (const auto p = place(0.3, 2.2)) {
        TruthObject o;
        o.kind = ap::ObjectKind::orange_object;
        o.colour = "orange";
        o.yaw_rad = uniform(rng, 0, std::numbers::pi);
        o.p_top_world_m = Eigen::Vector3d(p->x(), p->y(), look_.orange_thickness_m);
        s.objects.push_back(o);
      }
    }
    const bool disks = kind == Kind::objects;
    if (disks) {
      const int copies = training ? 2 : 1;
      // Training: the second copy of each colour lies in the MAV's own shadow, where a
      // person on site marks a disk in the shade too (the model must know both lights).
      const Eigen::Vector2d shade = s.mav.p_world_m.head<2>() -
                                    s.sun_world.head<2>() * (s.mav.p_world_m.z() / s.sun_world.z());
      // Two disks fit in the shadow (0.65 m across): two colours drawn per frame.
      const int shaded_first = std::uniform_int_distribution<int>(0, 3)(rng);
      const double shade_yaw = uniform(rng, 0, std::numbers::pi);
      for (int c = 0; c < copies; ++c)
        for (int n = 0; n < 4; ++n) {
          const char* name = kDiskColourNames[n];
          std::optional<Eigen::Vector2d> p;
          if (c == 1) {
            const int slot = (n - shaded_first + 4) % 4;
            if (slot >= 2) continue;
            const double a = shade_yaw + slot * std::numbers::pi;
            p = shade + 0.11 * Eigen::Vector2d(std::cos(a), std::sin(a));
            taken.push_back(*p);
          } else {
            p = place(0.8, 0.8);
          }
          if (!p) continue;
          TruthObject o;
          o.colour = name;
          o.on_base = !training && uniform(rng, 0, 1) < 0.2;
          o.p_top_world_m = Eigen::Vector3d(
              p->x(), p->y(), look_.disk_thickness_m + (o.on_base ? look_.base_height_m : 0.0));
          s.objects.push_back(o);
        }
    }
    if (kind != Kind::box && !training && uniform(rng, 0, 1) < 0.15) {
      // The drop box as a distractor of the object detector.
      if (const auto p = place(0.7, 1.5)) {
        TruthBox b;
        b.p_world_m = *p;
        b.yaw_rad = uniform(rng, 0, std::numbers::pi);
        b.size_x_m = look_.drop_box_size_x_m;
        b.size_y_m = look_.drop_box_size_y_m;
        s.box = b;
      }
    }
    // Another MAV between the camera and the ground, at least 1.5 m below.
    if (!training && height_m > 3.5 && uniform(rng, 0, 1) < 0.3) {
      if (const auto p = random_ground_point(rng, s.mav, 0.7))
        s.other_mavs.emplace_back(p->x(), p->y(), uniform(rng, 1.0, height_m - 1.5));
    }
    return s;
  }

 public:
  void build_scene(const FrameSpec& s, rr::Scene& scene) const {
    for (const TruthObject& o : s.objects) {
      if (o.kind == ap::ObjectKind::disk) {
        const auto c = static_cast<rr::DiskColour>(
            std::find(std::begin(kDiskColourNames), std::end(kDiskColourNames), o.colour) -
            std::begin(kDiskColourNames));
        if (o.on_base) {
          rr::add_treasure_disk_on_base(scene, look_, c, o.p_top_world_m.head<2>(), o.yaw_rad);
        } else {
          rr::add_treasure_disk(scene, look_, c, o.p_top_world_m.head<2>());
        }
      } else {
        rr::add_orange_object(scene, look_, o.p_top_world_m.head<2>(), o.yaw_rad);
      }
    }
    if (s.box) {
      const auto& b = *s.box;
      rr::add_drop_box(scene, b.p_world_m, b.yaw_rad, b.size_x_m, b.size_y_m,
                       look_.drop_box_wall_height_m, kBoxColours[b.wall_colour],
                       kBoxColours[b.floor_colour] * 0.7f);
    }
    for (const Eigen::Vector3d& m : s.other_mavs) rr::add_other_mav(scene, look_, m);
    rr::add_mav_shadow(scene, s.mav.p_world_m, look_.mav_diameter_m);
  }

  // An object counts when its whole outline is in the image and its centre shows it.
  void mark_visibility(FrameSpec& s, const std::vector<rr::Label>& labels) const {
    const rr::Pose cam = rr::camera_pose(rig_camera_, s.mav);
    const auto& lens = rig_camera_.lens;
    auto visible = [&](const std::vector<Eigen::Vector3d>& outline, const Eigen::Vector3d& centre,
                       std::initializer_list<rr::Label> want) {
      for (const auto& p : outline) {
        const auto uv = lens.project(cam.q_world_body.conjugate() * (p - cam.p_world_m));
        if (!uv || !lens.in_image(*uv)) return false;
      }
      const auto uv = lens.project(cam.q_world_body.conjugate() * (centre - cam.p_world_m));
      if (!uv) return false;
      const int u = static_cast<int>(std::lround(uv->x())),
                v = static_cast<int>(std::lround(uv->y()));
      if (u < 0 || v < 0 || u >= lens.width_px || v >= lens.height_px) return false;
      const rr::Label l = labels[static_cast<std::size_t>(v) * lens.width_px + u];
      return std::find(want.begin(), want.end(), l) != want.end();
    };
    for (TruthObject& o : s.objects) {
      std::vector<Eigen::Vector3d> outline;
      const double r =
          o.kind == ap::ObjectKind::disk ? look_.disk_diameter_m / 2 : look_.orange_length_m / 2;
      for (int i = 0; i < 8; ++i) {
        const double a = 2 * std::numbers::pi * i / 8;
        Eigen::Vector2d d(
            std::cos(a) * r,
            std::sin(a) * (o.kind == ap::ObjectKind::disk ? r : look_.orange_width_m / 2));
        d = Eigen::Rotation2Dd(o.yaw_rad) * d;
        outline.push_back(o.p_top_world_m + Eigen::Vector3d(d.x(), d.y(), 0));
      }
      o.in_view =
          visible(outline, o.p_top_world_m,
                  {o.kind == ap::ObjectKind::disk ? rr::Label::disk : rr::Label::orange_object});
    }
    if (s.box) {
      std::vector<Eigen::Vector3d> outline(s.box->rim_world_m.begin(), s.box->rim_world_m.end());
      if (s.kind != Kind::box) {
        s.box->in_view = false;
      } else {
        s.box->in_view =
            visible(outline, Eigen::Vector3d(s.box->p_world_m.x(), s.box->p_world_m.y(), 0.005),
                    {rr::Label::drop_box, rr::Label::shadow});
      }
    }
  }

  Eigen::Vector2d world_xy(const FrameSpec& s, const Eigen::Vector3d& p_rel_ground_m) const {
    return s.mav.p_world_m.head<2>() + (kGroundFromWorld.transpose() * p_rel_ground_m).head<2>();
  }

  void score_objects(const FrameSpec& s, const std::vector<ap::ObjectDetection>& found,
                     FrameResult& r) const {
    r.detected.assign(s.objects.size(), -1);
    r.errors_m.assign(s.objects.size(), 0.0);
    for (std::size_t k = 0; k < found.size(); ++k) {
      const ap::ObjectDetection& d = found[k];
      const Eigen::Vector2d p = world_xy(s, d.p_rel_ground_m);
      int best = -1;
      double best_m = 1e9;
      for (std::size_t i = 0; i < s.objects.size(); ++i) {
        const TruthObject& o = s.objects[i];
        const double radius = match_radius(s, o);
        const double e = (p - o.p_top_world_m.head<2>()).norm();
        if (o.kind == d.kind && e <= radius && e < best_m) {
          best = static_cast<int>(i);
          best_m = e;
        }
      }
      if (best < 0) {
        ++r.false_positives;
        // Say what the detection was nearest to, for the reader of the report.
        double near_m = 1e9;
        const TruthObject* nearest = nullptr;
        for (const TruthObject& o : s.objects) {
          const double e = (p - o.p_top_world_m.head<2>()).norm();
          if (e < near_m) near_m = e, nearest = &o;
        }
        char what[240];
        std::snprintf(what, sizeof what,
                      "%s %s at (%.2f, %.2f) score %.2f; nearest object %s%s%s %.2f m away",
                      d.colour.c_str(), ap::object_kind_name(d.kind), p.x(), p.y(), d.score,
                      nearest ? nearest->colour.c_str() : "none",
                      nearest && nearest->on_base ? " on a base" : "",
                      nearest && !nearest->in_view ? " (not wholly in view)" : "", near_m);
        r.false_positive_what.emplace_back(what);
        continue;
      }
      const TruthObject& o = s.objects[static_cast<std::size_t>(best)];
      if (o.colour != d.colour) {
        r.confusions.push_back(o.colour + "->" + d.colour);
        continue;
      }
      if (r.detected[static_cast<std::size_t>(best)] < 0) {
        r.detected[static_cast<std::size_t>(best)] = static_cast<int>(k);
        r.errors_m[static_cast<std::size_t>(best)] = best_m;
      }
    }
  }

  // A disk on a base is higher than the detector assumes (it knows only the ground):
  // it sees it along the right ray but reports it where that ray meets the ground,
  // off by the parallax base height x horizontal distance / height of the camera above it.
  double match_radius(const FrameSpec& s, const TruthObject& o) const {
    if (o.kind != ap::ObjectKind::disk) return look_.orange_length_m / 2;
    if (!o.on_base) return opt_.match_radius_m;
    const rr::Pose cam = rr::camera_pose(rig_camera_, s.mav);
    const double horizontal = (cam.p_world_m.head<2>() - o.p_top_world_m.head<2>()).norm();
    return opt_.match_radius_m + look_.base_height_m * horizontal /
                                     std::max(0.1, cam.p_world_m.z() - o.p_top_world_m.z());
  }

  // How four found corners (world x, y) fit the box: the worst and mean corner errors [m]
  // and where each found side lies across its truth side (rim corner j to j + 1; +: outside
  // the box), to tell a bias (an edge beside the rim) from noise.
  struct BoxFit {
    double worst_m = 1e9, mean_m = 1e9;
    std::array<double, 4> side_out_m{};
  };
  BoxFit fit_box(const FrameSpec& s, const std::array<Eigen::Vector2d, 4>& got) const {
    BoxFit f;
    // Any corner may be first, in either direction.
    for (int shift = 0; shift < 4; ++shift)
      for (int dir : {1, -1}) {
        double worst = 0, sum = 0;
        for (int i = 0; i < 4; ++i) {
          const int j = ((shift + dir * i) % 4 + 4) % 4;
          const double e = (got[i] - s.box->rim_world_m[j].head<2>()).norm();
          worst = std::max(worst, e);
          sum += e;
        }
        if (worst >= f.worst_m) continue;
        f.worst_m = worst;
        f.mean_m = sum / 4;
        for (int i = 0; i < 4; ++i) {
          const int j = ((shift + dir * i) % 4 + 4) % 4, k = ((j + dir) % 4 + 4) % 4;
          const Eigen::Vector2d a = s.box->rim_world_m[j].head<2>(),
                                b = s.box->rim_world_m[k].head<2>();
          const Eigen::Vector2d t = (b - a).normalized();
          Eigen::Vector2d n(-t.y(), t.x());
          if (n.dot(s.box->p_world_m - a) > 0) n = -n;
          f.side_out_m[static_cast<std::size_t>(dir == 1 ? j : k)] =
              0.5 * ((got[i] - a).dot(n) + (got[(i + 1) % 4] - a).dot(n));
        }
      }
    return f;
  }

  // Every rectangle the finder verified, as it fits the truth (for --explain).
  std::vector<std::string> explain_box(const FrameSpec& s, const ap::DropBoxDetector& d) const {
    std::vector<std::string> out;
    {
      // Where the rim's centre is in the bird's-eye image (as if the height were true).
      const Eigen::Vector3d rim(s.box->p_world_m.x(), s.box->p_world_m.y(),
                                look_.drop_box_wall_height_m);
      const Eigen::Vector3d rel = kGroundFromWorld * (rim - s.mav.p_world_m);
      const ap::ScaledBirdsEye& v = d.view();
      const Eigen::Vector2d uv = v.to_pixel(v.frame.from_ground_relative(rel), v.frame.height_m);
      const ap::DropBoxStats& st = d.finder().stats();
      char what[240];
      std::snprintf(what, sizeof what,
                    "truth centre at (%.0f, %.0f) px; %d segments, %d pairs, %d hypotheses, "
                    "%d verified; rejected: support %d, fit %d, angle %d, size %d, extension %d",
                    uv.x(), uv.y(), st.segments, st.pairs, st.hypotheses, st.verified,
                    st.rejected_support, st.rejected_fit, st.rejected_angle, st.rejected_size,
                    st.rejected_extension);
      out.emplace_back(what);
    }
    for (const ap::DropBoxCandidate& c : d.finder().verified()) {
      const auto rel = d.corners_rel_ground_m(c);
      std::array<Eigen::Vector2d, 4> got;
      for (int i = 0; i < 4; ++i) got[i] = world_xy(s, rel[i]);
      const BoxFit f = fit_box(s, got);
      char what[200];
      std::snprintf(
          what, sizeof what,
          "verified score %.2f at (%.0f, %.0f) px: corner error %.3f m, sides out %+.3f %+.3f "
          "%+.3f %+.3f m",
          c.score, c.centre_px.x, c.centre_px.y, f.worst_m, f.side_out_m[0], f.side_out_m[1],
          f.side_out_m[2], f.side_out_m[3]);
      out.emplace_back(what);
    }
    return out;
  }

  void score_box(const FrameSpec& s, const ap::DropBoxDetection& d, FrameResult& r) const {
    std::array<Eigen::Vector2d, 4> got;
    for (int i = 0; i < 4; ++i) got[i] = world_xy(s, d.corners_rel_ground_m[i]);
    const BoxFit f = fit_box(s, got);
    const double best_max = f.worst_m, best_mean = f.mean_m;
    r.box_side_out_m = f.side_out_m;
    // A box found where there is none is a false positive, not a detection.
    if (best_max > 0.5 * std::min(s.box->size_x_m, s.box->size_y_m)) {
      ++r.false_positives;
      return;
    }
    r.box_detected = true;
    r.box_corner_error_m = best_max;
    r.box_corner_mean_m = best_mean;
  }

 private:
  Options opt_;
  rr::GroundAppearance ground_;
  rr::TreasureHuntLook look_;
  rr::CameraConfig rig_camera_;
  ap::CameraModel model_;
  ap::ObjectPerceptionConfig objects_cfg_;
  ap::DropBoxConfig box_cfg_;
  std::vector<Eigen::Vector2d> marking_points_;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

template <typename F>
void parallel_for(int n, int jobs, F&& body) {
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  for (int j = 0; j < std::max(1, jobs); ++j)
    threads.emplace_back([&, j] {
      body(-1 - j, 0);  // set-up call for worker j
      for (int i = next++; i < n; i = next++) body(j, i);
    });
  for (auto& t : threads) t.join();
}

int write_training_set(const Evaluation& e) {
  const Options& o = e.options();
  fs::create_directories(o.training_set);
  // A seed stream of its own: the training frames are never evaluation frames.
  const auto specs = e.draw_specs(o.seed ^ 0x747261696e696e67ULL, true);
  Evaluation::Worker worker(e);
  std::ofstream marks(o.training_set / "marks.yaml");
  marks << "# Marked training frames for train_colours (written by c3_perception_evaluation\n"
           "# --training-set): rectangles around disks, polygons inside orange objects.\n"
           "images:\n";
  int marked = 0;
  for (FrameSpec s : specs) {
    std::vector<rr::Label> labels;
    const cv::Mat rgb = worker.render(s, &labels);
    e.mark_visibility(s, labels);
    char name[64];
    std::snprintf(name, sizeof name, "train_%02d.png", s.index);
    cv::Mat bgr;
    cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
    cv::imwrite((o.training_set / name).string(), bgr);
    const json objects = e.training_marks(s);
    marks << "  - image: " << name << "\n    objects:\n";
    for (const json& m : objects) {
      marks << "      - " << m.dump() << "\n";
      ++marked;
    }
    if (objects.empty()) marks << "      []\n";
  }
  std::printf("training set: %zu images, %d marked objects in %s\n", specs.size(), marked,
              o.training_set.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "c3_perception_evaluation: the Challenge 3 object and drop-box detectors on seeded "
      "frames rendered by the rig, with truth from the scene (docs/perception.md)."};
  app.add_option("--models", o.models, "models folder")->capture_default_str();
  app.add_option("--out", o.out, "report folder")->capture_default_str();
  app.add_option("--prototypes", o.prototypes,
                 "colour prototype file (default: the configured one)");
  app.add_option("--camera-scale", o.camera_scale, "render at this fraction of the resolution")
      ->check(CLI::Range(0.1, 1.0))
      ->capture_default_str();
  app.add_option("--samples-per-height", o.samples_per_height, "object frames per metre of height")
      ->capture_default_str();
  app.add_option("--free-frames", o.free_frames, "object-free frames")->capture_default_str();
  app.add_option("--box-frames", o.box_frames, "drop-box frames")->capture_default_str();
  app.add_option("--box-height", o.box_height_m, "MAV height over the drop box [m]")
      ->capture_default_str();
  app.add_option("--max-tilt-deg", o.max_tilt_deg, "largest body tilt [deg]")
      ->capture_default_str();
  app.add_option("--height-sigma", o.height_sigma_m,
                 "error of the height given to the detectors [m]")
      ->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the frame set")->capture_default_str();
  app.add_option("-j,--jobs", o.jobs, "worker threads")->capture_default_str();
  app.add_flag("--explain", o.explain, "list why the detector refused blobs in frames with a miss");
  app.add_flag("--box-only", o.box_only,
               "evaluate only the box frames of the set (the same frames as in a whole run)");
  app.add_flag("--dataset", o.dataset, "write the frames, detect requests and in-process answers");
  app.add_option("--training-set", o.training_set,
                 "write marked training frames to this folder and stop");
  app.add_option("--training-images", o.training_images, "training frames")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    Evaluation e(o);
    if (!o.training_set.empty()) return write_training_set(e);
    fs::create_directories(o.out);
    if (o.dataset) fs::create_directories(o.out / "frames");
    std::vector<FrameSpec> specs = e.draw_specs(o.seed, false);
    // The same box frames as in a whole run (one random stream draws all kinds), alone.
    if (o.box_only) std::erase_if(specs, [](const FrameSpec& s) { return s.kind != Kind::box; });
    std::vector<FrameResult> results(specs.size());
    std::vector<FrameSpec> scored(specs);
    std::vector<std::unique_ptr<Evaluation::Worker>> workers(
        static_cast<std::size_t>(std::max(1, o.jobs)));
    std::atomic<int> done{0};
    std::mutex print;
    parallel_for(static_cast<int>(specs.size()), o.jobs, [&](int j, int i) {
      if (j < 0) {
        workers[static_cast<std::size_t>(-1 - j)] = std::make_unique<Evaluation::Worker>(e);
        return;
      }
      cv::Mat image;
      results[static_cast<std::size_t>(i)] = workers[static_cast<std::size_t>(j)]->run(
          scored[static_cast<std::size_t>(i)], o.dataset ? &image : nullptr);
      if (o.dataset) {
        char name[64];
        std::snprintf(name, sizeof name, "frames/%05d.png",
                      scored[static_cast<std::size_t>(i)].index);
        cv::Mat bgr;
        cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
        cv::imwrite((o.out / name).string(), bgr);
      }
      const int n = ++done;
      if (n % 200 == 0) {
        std::lock_guard lock(print);
        std::fprintf(stderr, "c3_perception_evaluation: %d/%zu frames\n", n, specs.size());
      }
    });
    // Visibility was marked in the worker's copy; redo it here for the report (cheap).
    // (The worker's run() took its spec by value, so rebuild the truth flags from results.)
    std::map<std::string, std::map<int, std::pair<int, int>>>
        per_colour;  // colour -> height -> (hit, n)
    std::map<std::string, int> confusions;
    std::vector<double> errors_4m, errors_all, box_errors, detect_ms_full;
    int free_fp = 0, object_fp = 0, box_found = 0, box_n = 0, box_fp = 0, free_n = 0;
    std::vector<std::string> fp_examples, miss_examples;
    std::ofstream frames_log(o.out / "frames.jsonl");
    std::ofstream requests, answers;
    if (o.dataset) {
      requests.open(o.out / "requests.jsonl");
      answers.open(o.out / "answers_in_process.jsonl");
    }
    for (std::size_t i = 0; i < specs.size(); ++i) {
      const FrameSpec& s = scored[i];
      const FrameResult& r = results[i];
      json line = {{"index", s.index},
                   {"kind", kind_name(s.kind)},
                   {"height_m", s.height_m},
                   {"tilt_deg", s.tilt_deg},
                   {"false_positives", r.false_positives},
                   {"confusions", r.confusions},
                   {"detect_ms", r.detect_ms}};
      if (o.dataset) {
        char name[64];
        std::snprintf(name, sizeof name, "frames/%05d.png", s.index);
        requests << e.request(s, name).dump() << '\n';
        answers << json{{"id", s.index},
                        {"status", "ok"},
                        {"message", ""},
                        {"detections", r.answer}}
                       .dump()
                << '\n';
      }
      for (const auto& c : r.confusions) ++confusions[c];
      if (s.kind == Kind::box && s.box) {
        const Eigen::Vector2d off = s.box->p_world_m - s.mav.p_world_m.head<2>();
        line["box"] = {{"in_view", s.box->in_view},
                       {"detected", r.box_detected},
                       {"corner_error_m", r.box_corner_error_m},
                       {"side_out_m", r.box_side_out_m},
                       {"yaw_deg", s.box->yaw_rad / kDeg},
                       {"from_nadir_m", {off.x(), off.y()}},
                       {"height_error_m", s.height_error_m},
                       {"wall_colour", s.box->wall_colour},
                       {"floor_colour", s.box->floor_colour},
                       {"sun_world", {s.sun_world.x(), s.sun_world.y(), s.sun_world.z()}}};
        if (!r.explanations.empty()) line["box"]["explanations"] = r.explanations;
      }
      if (s.kind == Kind::box) {
        if (s.box && s.box->in_view) {
          ++box_n;
          if (r.box_detected) {
            ++box_found;
            box_errors.push_back(r.box_corner_error_m);
          }
        }
        box_fp += r.false_positives;
      } else {
        (s.kind == Kind::free ? free_fp : object_fp) += r.false_positives;
        free_n += s.kind == Kind::free;
        for (const auto& w : r.false_positive_what)
          if (fp_examples.size() < 20) fp_examples.push_back(std::to_string(s.index) + ": " + w);
        const int hbin = static_cast<int>(std::lround(s.height_m));
        for (std::size_t k = 0; k < s.objects.size(); ++k) {
          const TruthObject& t = s.objects[k];
          if (!t.in_view) continue;
          auto& cell = per_colour[t.colour][hbin];
          ++cell.second;
          if (r.detected[k] < 0 && miss_examples.size() < 60) {
            char what[160];
            std::snprintf(what, sizeof what, "%d: %s%s at (%.2f, %.2f), MAV at %.1f m", s.index,
                          t.colour.c_str(), t.on_base ? " on a base" : "", t.p_top_world_m.x(),
                          t.p_top_world_m.y(), s.height_m);
            miss_examples.emplace_back(what);
            for (const auto& x : r.explanations)
              if (x.rfind(t.colour + ":", 0) == 0) miss_examples.push_back("    refused " + x);
          }
          if (r.detected[k] >= 0) {
            ++cell.first;
            errors_all.push_back(r.errors_m[k]);
            if (hbin == 4 && t.kind == ap::ObjectKind::disk && !t.on_base)
              errors_4m.push_back(r.errors_m[k]);
          }
        }
        if (s.kind == Kind::objects) detect_ms_full.push_back(r.detect_ms);
      }
      frames_log << line.dump() << '\n';
    }
    // Report.
    json report;
    std::printf("Challenge 3 perception on rendered frames (seed %llu, camera scale %.2f)\n",
                static_cast<unsigned long long>(o.seed), o.camera_scale);
    std::printf("\nDetection rate per colour and height (detected/in view):\n  colour ");
    for (double h = o.min_height_m; h <= o.max_height_m + 1e-9; h += 1) std::printf("  %5.0f m", h);
    std::printf("   all\n");
    for (const auto& [colour, bins] : per_colour) {
      int hit = 0, n = 0;
      std::printf("  %-7s", colour.c_str());
      for (double h = o.min_height_m; h <= o.max_height_m + 1e-9; h += 1) {
        const auto it = bins.find(static_cast<int>(h));
        const auto cell = it == bins.end() ? std::pair<int, int>{0, 0} : it->second;
        hit += cell.first, n += cell.second;
        std::printf("  %3d/%-3d", cell.first, cell.second);
        report["rate"][colour][std::to_string(static_cast<int>(h))] = {cell.first, cell.second};
      }
      std::printf("  %.3f\n", n ? static_cast<double>(hit) / n : NAN);
      report["rate"][colour]["all"] = n ? static_cast<double>(hit) / n : 0.0;
    }
    if (!miss_examples.empty()) std::printf("Missed (first %zu):\n", miss_examples.size());
    for (const auto& w : miss_examples) std::printf("  %s\n", w.c_str());
    std::printf("\nColour confusions: %zu kinds\n", confusions.size());
    for (const auto& [c, n] : confusions) std::printf("  %s: %d\n", c.c_str(), n);
    report["confusions"] = confusions;
    std::printf(
        "False positives: %d in %d object-free frames (%.1f per 1000), %d in object frames\n",
        free_fp, free_n, free_n ? 1000.0 * free_fp / free_n : 0.0, object_fp);
    for (const auto& w : fp_examples) std::printf("  %s\n", w.c_str());
    report["false_positives_free"] = free_fp;
    report["free_frames"] = free_n;
    report["false_positives_object_frames"] = object_fp;
    std::printf(
        "Position error of disks on the ground at 4 m: median %.3f m, p95 %.3f m, max %.3f m "
        "(%zu)\n",
        quantile(errors_4m, 0.5), quantile(errors_4m, 0.95), quantile(errors_4m, 1.0),
        errors_4m.size());
    report["position_error_4m_m"] = {{"median", quantile(errors_4m, 0.5)},
                                     {"p95", quantile(errors_4m, 0.95)},
                                     {"max", errors_4m.empty() ? 0.0 : quantile(errors_4m, 1.0)}};
    std::printf(
        "Drop box from %.0f m: %d/%d detected (%.3f), corner error median %.3f m, p95 %.3f m, max "
        "%.3f m; %d false boxes\n",
        o.box_height_m, box_found, box_n, box_n ? static_cast<double>(box_found) / box_n : NAN,
        quantile(box_errors, 0.5), quantile(box_errors, 0.95), quantile(box_errors, 1.0), box_fp);
    report["drop_box"] = {
        {"detected", box_found},
        {"in_view", box_n},
        {"false", box_fp},
        {"corner_error_median_m", quantile(box_errors, 0.5)},
        {"corner_error_p95_m", box_errors.empty() ? 0.0 : quantile(box_errors, 0.95)},
        {"corner_error_max_m", box_errors.empty() ? 0.0 : quantile(box_errors, 1.0)}};
    std::printf("Detector wall time per object frame (with %d jobs): median %.1f ms\n", o.jobs,
                quantile(detect_ms_full, 0.5));
    std::ofstream(o.out / "report.json") << report.dump(2) << '\n';
    return 0;
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "c3_perception_evaluation: %s\n", ex.what());
    return 2;
  }
}
