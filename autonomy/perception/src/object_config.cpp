// Loader of models/autonomy/object_perception.yaml (object_detector.hpp).
#include <cmath>

#include "autonomy/perception/object_detector.hpp"
#include "firmware_bridge/params/eigen_values.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception {

using firmware_bridge::params::ParameterNode;

namespace {

ObjectShape load_shape(const ParameterNode& n, ObjectKind kind) {
  ObjectShape s;
  s.kind = kind;
  s.length_m = n.number("length_m", 0.01, 10.0);
  s.width_m = n.number("width_m", 0.01, s.length_m);
  s.top_height_m = n.number("top_height_m", 0.0, 2.0);
  s.min_area_ratio = n.number("min_area_ratio", 0.0, 1.0);
  s.max_area_ratio = n.number("max_area_ratio", 1.0, 100.0);
  s.min_aspect = n.number("min_aspect", 1.0, 100.0);
  s.max_aspect = n.number("max_aspect", s.min_aspect, 100.0);
  s.min_convexity = n.number("min_convexity", 0.0, 1.0);
  return s;
}

std::uint8_t likelihood_byte(const ParameterNode& n, const std::string& key) {
  return static_cast<std::uint8_t>(std::lround(255.0 * n.number(key, 0.0, 1.0)));
}

ObjectDetectorParams load_detector(const ParameterNode& n) {
  ObjectDetectorParams p;
  p.target_object_px = n.number("target_object_px", 4.0, 1000.0);
  p.max_tilt_rad = n.number("max_tilt_deg", 0.0, 89.0) * M_PI / 180.0;
  p.min_height_m = n.number("min_height_m", 0.01, 100.0);
  p.seed_likelihood = likelihood_byte(n, "seed_likelihood");
  p.roi_margin_px = static_cast<int>(n.integer("roi_margin_px", 0, 1000));
  p.coarse_search_above_px = n.number("coarse_search_above_px", 0.0, 1e9);
  p.coarse_scale_ratio = n.number("coarse_scale_ratio", 0.1, 1.0);
  p.mser_delta = static_cast<int>(n.integer("mser_delta", 1, 255));
  p.mser_max_variation = n.number("mser_max_variation", 0.01, 10.0);
  p.min_mean_likelihood = n.number("min_mean_likelihood", 0.0, 1.0);
  p.min_contrast = n.number("min_contrast", 0.0, 1.0);
  p.contrast_circle_scale = n.number("contrast_circle_scale", 1.0, 10.0);
  p.contrast_circle_samples = static_cast<int>(n.integer("contrast_circle_samples", 4, 1024));
  p.duplicate_distance_ratio = n.number("duplicate_distance_ratio", 0.0, 10.0);
  p.shape_free_height_m = n.number("shape_free_height_m", 0.0, 100.0);
  p.track_window_m = n.number("track_window_m", 0.05, 100.0);
  p.track_max_misses = static_cast<int>(n.integer("track_max_misses", 0, 1000));
  p.attached_scale = n.number("attached_scale", 0.01, 1.0);
  p.attached_min_area_fraction = n.number("attached_min_area_fraction", 0.0, 1.0);
  p.attached_likelihood = likelihood_byte(n, "attached_likelihood");
  p.attached_disk_body_m = firmware_bridge::params::vector3(n, "attached_disk_body_m");
  p.attached_max_offset_m = n.number("attached_max_offset_m", 0.0, 10.0);
  return p;
}

}  // namespace

ObjectPerceptionConfig load_object_perception_config(const std::filesystem::path& path) {
  const ParameterNode root = ParameterNode::load_file(path);
  root.expect_keys({"detector", "disk", "orange_object", "colour_prototypes"});
  ObjectPerceptionConfig cfg;
  cfg.detector = load_detector(root.child("detector"));
  cfg.disk = load_shape(root.child("disk"), ObjectKind::disk);
  cfg.orange_object = load_shape(root.child("orange_object"), ObjectKind::orange_object);
  const std::filesystem::path prototypes =
      path.parent_path() / (root.text("colour_prototypes") + ".yaml");
  if (!std::filesystem::exists(prototypes))
    root.fail("colour_prototypes", "a prototype file (no " + prototypes.string() + ")");
  cfg.colours = load_colour_model(prototypes);
  return cfg;
}

}  // namespace autonomy::perception
