#include "autonomy/perception_tool/detect_service.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "autonomy/perception/config.hpp"
#include "autonomy/perception/drop_box_detector.hpp"
#include "autonomy/perception/ground_frame.hpp"
#include "autonomy/perception/object_detector.hpp"
#include "autonomy/perception/pattern_detector.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception_tool {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& expected) {
  throw std::invalid_argument(field + ": expected " + expected);
}

const json& field(const json& request, const std::string& key) {
  if (!request.contains(key)) bad(key, "a value (missing)");
  return request.at(key);
}

double finite_number(const json& request, const std::string& key) {
  const json& v = field(request, key);
  if (!v.is_number()) bad(key, "a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad(key, "a finite number");
  return x;
}

Eigen::Quaterniond attitude(const json& request) {
  const json& q = field(request, "quaternion_wxyz");
  if (!q.is_array() || q.size() != 4) bad("quaternion_wxyz", "[w, x, y, z]");
  double c[4];
  for (int i = 0; i < 4; ++i) {
    if (!q[i].is_number() || !std::isfinite(q[i].get<double>()))
      bad("quaternion_wxyz", "four finite numbers");
    c[i] = q[i].get<double>();
  }
  const Eigen::Quaterniond out(c[0], c[1], c[2], c[3]);
  if (std::fabs(out.norm() - 1.0) > 1e-3) bad("quaternion_wxyz", "a unit quaternion");
  return out.normalized();
}

// The image, its scale against the camera and the camera for that scale.
struct LoadedImage {
  cv::Mat pixels;  // RGB (3 channels) or mono
  double factor = 1.0;
};

LoadedImage load_image(const json& request, const perception::CameraModel& camera) {
  const json& path_field = field(request, "image");
  if (!path_field.is_string() || path_field.get<std::string>().empty()) bad("image", "a file path");
  const fs::path path = path_field.get<std::string>();
  std::error_code ec;
  if (!fs::is_regular_file(path, ec))
    bad("image", "a readable image file (no " + path.string() + ")");
  cv::Mat raw = cv::imread(path.string(), cv::IMREAD_UNCHANGED);
  if (raw.empty()) bad("image", "an image OpenCV can read (" + path.string() + " is not)");
  if (raw.depth() != CV_8U) bad("image", "8 bits per channel");
  LoadedImage out;
  if (raw.channels() == 3) {
    cv::cvtColor(raw, out.pixels, cv::COLOR_BGR2RGB);
  } else if (raw.channels() == 4) {
    cv::cvtColor(raw, out.pixels, cv::COLOR_BGRA2RGB);
  } else {
    out.pixels = raw;
  }
  const long w = camera.width_px(), h = camera.height_px();
  const long iw = out.pixels.cols, ih = out.pixels.rows;
  // The same factor on both axes: iw / w == ih / h, exactly in integers.
  if (iw * h != ih * w || iw > w || iw < 16)
    bad("image", "the camera's size " + std::to_string(w) + "x" + std::to_string(h) +
                     " or smaller by a common factor (got " + std::to_string(iw) + "x" +
                     std::to_string(ih) + ")");
  out.factor = static_cast<double>(iw) / static_cast<double>(w);
  return out;
}

json vec(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}
json px(const cv::Point2d& p) {
  return json::array({p.x, p.y});
}

cv::Point2d project_relative(const perception::CameraModel& camera, const Eigen::Quaterniond& q,
                             const Eigen::Vector3d& p_rel_ground_m) {
  const Eigen::Vector3d v = perception::make_ground_frame(camera, q, 0.0, 0.0)
                                .camera_from_ground_relative(p_rel_ground_m);
  std::vector<cv::Point2d> out;
  perception::project_points(camera, {cv::Point3d(v.x(), v.y(), v.z())}, out);
  return out.front();
}

}  // namespace

struct DetectService::Detectors {
  std::optional<perception::PerceptionConfig> landing;
  std::optional<perception::ObjectPerceptionConfig> objects;
  std::optional<perception::DropBoxConfig> drop_box;
  // One detector per camera and image size: their tables depend on both.
  std::map<std::string, std::unique_ptr<perception::ObjectDetector>> object_detectors;
  std::map<std::string, std::unique_ptr<perception::DropBoxDetector>> box_detectors;
};

DetectService::DetectService(fs::path models_dir)
    : models_dir_(std::move(models_dir)),
      cameras_(models_dir_),
      detectors_(std::make_unique<Detectors>()) {}

DetectService::~DetectService() = default;

std::string DetectService::answer_line(const std::string& line) {
  json request;
  json id = nullptr;
  try {
    request = json::parse(line);
  } catch (const json::exception& e) {
    return json{{"id", nullptr},
                {"status", "error"},
                {"message", std::string("not JSON: ") + e.what()},
                {"detections", json::array()}}
        .dump();
  }
  if (request.is_object() && request.contains("id")) id = request["id"];
  try {
    if (!request.is_object()) bad("request", "a JSON object");
    json out = answer(request);
    out["id"] = id;
    return out.dump();
  } catch (const std::exception& e) {
    return json{
        {"id", id}, {"status", "error"}, {"message", e.what()}, {"detections", json::array()}}
        .dump();
  }
}

json DetectService::answer(const json& request) {
  const json& camera_field = field(request, "camera");
  if (!camera_field.is_string()) bad("camera", "a camera name (models/cameras)");
  const std::string camera_name = camera_field.get<std::string>();
  const CatalogueCamera& camera = cameras_.get(camera_name);
  const json& detector_field = field(request, "detector");
  const std::string detector = detector_field.is_string() ? detector_field.get<std::string>() : "";
  if (detector != "landing_pattern" && detector != "objects" && detector != "drop_box")
    bad("detector", "\"landing_pattern\", \"objects\" or \"drop_box\"");
  if (detector != "landing_pattern" &&
      camera.format != firmware_bridge::camera_model::PixelFormat::rgb8)
    bad("camera", "a colour camera for the " + detector + " detector (" + camera_name +
                      " delivers grey images)");
  const Eigen::Quaterniond q = attitude(request);
  const double height_m = finite_number(request, "height_m");
  if (height_m <= 0 || height_m > 1000) bad("height_m", "a height above the ground in (0, 1000] m");
  const LoadedImage image = load_image(request, camera.model);
  const perception::CameraModel model =
      image.factor == 1.0 ? camera.model : camera.model.scaled(image.factor);
  const std::string key = camera_name + "@" + std::to_string(image.pixels.cols);

  json detections = json::array();
  if (detector == "landing_pattern") {
    if (!detectors_->landing)
      detectors_->landing =
          perception::load_perception_config(models_dir_ / "autonomy" / "perception.yaml");
    perception::PatternGeometry pattern = detectors_->landing->pattern;
    if (request.contains("pattern_height_m")) {
      pattern.height_above_ground_m = finite_number(request, "pattern_height_m");
      if (pattern.height_above_ground_m < 0 || pattern.height_above_ground_m >= height_m)
        bad("pattern_height_m", "a height in [0, height_m)");
    }
    cv::Mat gray = image.pixels;
    if (gray.channels() == 3) cv::cvtColor(image.pixels, gray, cv::COLOR_RGB2GRAY);
    // A fresh detector per request: requests are independent images, not a sequence.
    perception::PatternDetector det(model, pattern, detectors_->landing->detector);
    if (const auto d = det.detect(gray, 0.0, q, height_m)) {
      detections.push_back({{"kind", "landing_pattern"},
                            {"center_px", px(project_relative(model, q, d->p_rel_ground_m))},
                            {"relative_ned_m", vec(d->p_rel_ground_m)},
                            {"score", d->confidence}});
    }
  } else if (detector == "objects") {
    if (image.pixels.channels() != 3) bad("image", "a colour image for the object detector");
    if (!detectors_->objects)
      detectors_->objects = perception::load_object_perception_config(models_dir_ / "autonomy" /
                                                                      "object_perception.yaml");
    auto& det = detectors_->object_detectors[key];
    if (!det) det = std::make_unique<perception::ObjectDetector>(model, *detectors_->objects);
    det->stop_tracking();
    const perception::ObjectFrameResult r = det->detect(image.pixels, q, height_m);
    for (const perception::ObjectDetection& d : r.detections) {
      detections.push_back({{"kind", perception::object_kind_name(d.kind)},
                            {"colour", d.colour},
                            {"center_px", px(d.center_px)},
                            {"relative_ned_m", vec(d.p_rel_ground_m)},
                            {"score", d.score}});
    }
  } else {
    if (!detectors_->drop_box)
      detectors_->drop_box =
          perception::load_drop_box_config(models_dir_ / "autonomy" / "drop_box.yaml");
    auto& det = detectors_->box_detectors[key];
    if (!det) det = std::make_unique<perception::DropBoxDetector>(model, *detectors_->drop_box);
    if (const auto d = det->detect(image.pixels, q, height_m)) {
      json corners = json::array();
      for (const Eigen::Vector3d& c : d->corners_rel_ground_m) corners.push_back(vec(c));
      detections.push_back({{"kind", "drop_box"},
                            {"center_px", px(d->center_px)},
                            {"relative_ned_m", vec(d->p_rel_ground_m)},
                            {"corners_relative_ned_m", corners},
                            {"score", d->score}});
    }
  }
  return json{{"status", "ok"}, {"message", ""}, {"detections", detections}};
}

}  // namespace autonomy::perception_tool
