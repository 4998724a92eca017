#include "autonomy/perception/config.hpp"

#include <cmath>

#include "firmware_bridge/camera_model/camera_description.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception {

using firmware_bridge::params::ParameterNode;

namespace {
constexpr double kDegToRad = M_PI / 180.0;
}

CameraModel load_camera(const ParameterNode& node, const std::filesystem::path& cameras_dir) {
  namespace cm = firmware_bridge::camera_model;
  CameraModel c;
  c.name = node.text("name");
  c.id = static_cast<int>(node.integer("id", 0, 255));
  const std::string file = node.text("camera_file");
  const std::filesystem::path path = cameras_dir / (file + ".yaml");
  if (!std::filesystem::exists(path)) {
    node.fail("camera_file", "a camera in " + cameras_dir.string() + " (no " + path.string() + ")");
  }
  const cm::CameraDescription camera = cm::load_camera_description(path);
  c.lens = camera.lens;
  const cm::BodyFrdMount mount = cm::to_body_frd(camera.mount);
  c.R_body_camera = mount.R_body_camera;
  c.p_body_camera_m = mount.p_body_camera_m;
  const double max_fov_deg = 2.0 * camera.lens.max_half_angle_rad / kDegToRad;
  c.max_incidence_rad = 0.5 * node.number("field_of_view_deg", 1.0, max_fov_deg + 1e-9) * kDegToRad;
  return c;
}

PerceptionConfig load_perception_config(const ParameterNode& root,
                                        const std::filesystem::path& cameras_dir) {
  PerceptionConfig cfg;
  const ParameterNode pat = root.child("pattern");
  cfg.pattern.platform_side_m = pat.number("platform_side_m", 1e-3, 100.0);
  cfg.pattern.ring_outer_diameter_m = pat.number("ring_outer_diameter_m", 1e-3, 100.0);
  cfg.pattern.line_width_m =
      pat.number("line_width_m", 1e-4, 0.25 * cfg.pattern.ring_outer_diameter_m);
  cfg.pattern.height_above_ground_m = pat.number("height_above_ground_m");

  const ParameterNode d = root.child("detector");
  DetectorParams& p = cfg.detector;
  p.rho_target_px = d.number("rho_target_px", 1.0, 1e4);
  p.rho_min_px = d.number("rho_min_px", 1.0, 1e4);
  p.min_line_width_px = d.number("min_line_width_px", 0.5, 100.0);
  p.grid_stride_px = static_cast<int>(d.integer("grid_stride_px", 2, 1024));
  p.max_range_m = d.number("max_range_m", 0.1, 1e4);
  p.min_depression_rad = d.number("min_depression_deg", 0.0, 89.0) * kDegToRad;
  p.region_outside_penalty = d.number("region_outside_penalty", 0.0, 1e3);
  p.region_max_cells = static_cast<int>(d.integer("region_max_cells", 2, 4096));
  p.max_birdseye_pixels = d.number("max_birdseye_pixels", 100.0, 1e9);
  p.map_node_stride_px = static_cast<int>(d.integer("map_node_stride_px", 1, 256));
  p.gradient_quantile = d.number("gradient_quantile", 1e-6, 1.0);
  p.min_gradient_l1 = static_cast<int>(d.integer("min_gradient_l1", 1, 2040));
  p.line_search_slack_px = d.number("line_search_slack_px", 0.0, 100.0);
  p.opposite_gradient_cos = d.number("opposite_gradient_cos", -1.0, 1.0);
  p.radius_tolerance = d.number("radius_tolerance", 0.0, 0.95);
  p.height_uncertainty_m = d.number("height_uncertainty_m", 0.0, 10.0);
  p.circle_min_support = d.number("circle_min_support", 0.0, 100.0);
  p.max_circle_candidates = static_cast<int>(d.integer("max_circle_candidates", 1, 1000));
  p.line_angle_bin_rad = d.number("line_angle_bin_deg", 0.01, 45.0) * kDegToRad;
  p.line_max_offset_px = d.number("line_max_offset_px", 0.1, 1000.0);
  p.line_min_support = d.number("line_min_support", 0.0, 100.0);
  p.perpendicular_tolerance_rad = d.number("perpendicular_tolerance_deg", 0.0, 89.0) * kDegToRad;
  p.ring_min_support = d.number("ring_min_support", 0.0, 100.0);
  p.min_confidence = d.number("min_confidence", 0.0, 1.0);
  p.overlay_edge_band_px = d.number("overlay_edge_band_px", 0.0, 10.0);
  p.overlay_band_max_line_share = d.number("overlay_band_max_line_share", 0.0, 0.5);
  p.track_confidence = d.number("track_confidence", 0.0, 1.0);
  p.track_window_margin_m = d.number("track_window_margin_m", 0.0, 1e3);
  p.track_max_misses = static_cast<int>(d.integer("track_max_misses", 1, 1000000));
  p.min_height_above_pattern_m = d.number("min_height_above_pattern_m", 0.0, 1e3);

  const ParameterNode cams = root.child("cameras");
  if (!cams.is_sequence()) cams.fail("", "a list of cameras");
  for (std::size_t i = 0; i < cams.size(); ++i)
    cfg.cameras.push_back(load_camera(cams.element(i), cameras_dir));
  return cfg;
}

PerceptionConfig load_perception_config(const std::filesystem::path& path) {
  // models/autonomy/perception.yaml names the camera files of models/cameras/.
  return load_perception_config(ParameterNode::load_file(path),
                                path.parent_path().parent_path() / "cameras");
}

}  // namespace autonomy::perception
