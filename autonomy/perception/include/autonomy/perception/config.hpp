#pragma once
// Parameters of the landing-pattern perception, loaded once from
// models/autonomy/perception.yaml into typed structs.

#include <filesystem>
#include <vector>

#include "autonomy/perception/camera_model.hpp"

namespace firmware_bridge::params {
class ParameterNode;
}

namespace autonomy::perception {

//! The crossed circle on the platform (all in metres).
struct PatternGeometry {
  double platform_side_m = 1.5;        //!< white square platform side [m]
  double ring_outer_diameter_m = 1.3;  //!< outer diameter of the black ring [m]
  double line_width_m = 0.05;          //!< ring and cross line width [m]
  double height_above_ground_m = 1.7;  //!< pattern plane above the ground [m]

  //! Outer ring radius r [m].
  double outer_radius_m() const { return 0.5 * ring_outer_diameter_m; }
  //! Radius of the ring's centre line [m].
  double ring_mid_radius_m() const { return outer_radius_m() - 0.5 * line_width_m; }
};

//! Tunables of the detector (see the YAML for their meaning).
struct DetectorParams {
  double rho_target_px = 60;             //!< bird's-eye pattern diameter [px]
  double rho_min_px = 20;                //!< least source pattern diameter searched [px]
  double min_line_width_px = 2.5;        //!< least bird's-eye line width [px]
  int grid_stride_px = 16;               //!< resolution grid stride k [px]
  double max_range_m = 40;               //!< horizontal search range [m]
  double min_depression_rad = 0.05;      //!< rays nearer the horizon are ignored [rad]
  double region_outside_penalty = 0.05;  //!< rectangle cost of a cell without resolution [1]
  int region_max_cells = 64;             //!< ground grid cells per side [1]
  double max_birdseye_pixels = 1.4e6;    //!< bird's-eye area cap [px]
  int map_node_stride_px = 8;            //!< exact remap node stride [px]
  double gradient_quantile = 0.08;       //!< top fraction of gradients searched [1]
  int min_gradient_l1 = 60;              //!< least Sobel |gx|+|gy| [1]
  double line_search_slack_px = 1.6;     //!< line search half range around the width [px]
  double opposite_gradient_cos = 0.85;   //!< partner gradient alignment [1]
  double radius_tolerance = 0.25;        //!< relative ring radius search range [1]
  double height_uncertainty_m = 0.5;     //!< absolute error of the input height allowed for [m]
  double circle_min_support = 0.3;       //!< circle Hough peak vs full ring [1]
  int max_circle_candidates = 6;         //!< hypotheses per frame [1]
  double line_angle_bin_rad = 0.035;     //!< line Hough angle bin [rad]
  double line_max_offset_px = 4;         //!< cross line distance from hypothesis [px]
  double line_min_support = 0.3;         //!< line Hough peak vs full line [1]
  double perpendicular_tolerance_rad = 0.14;     //!< cross perpendicularity [rad]
  double ring_min_support = 0.35;                //!< ring votes for a height measurement [1]
  double min_confidence = 0.8;                   //!< overlay agreement for a detection [1]
  double overlay_edge_band_px = 0.9;             //!< overlay: mixed pixels about an edge [px]
  double overlay_band_max_line_share = 1.0 / 3;  //!< ... at most this share of the line [1]
  double track_confidence = 0.85;                //!< overlay agreement to start tracking [1]
  double track_window_margin_m = 1.0;            //!< tracking window margin [m]
  int track_max_misses = 3;                      //!< misses before full detection again [frames]
  double min_height_above_pattern_m = 0.4;       //!< least camera height over the pattern [m]
};

//! Everything the perception reads from its YAML.
struct PerceptionConfig {
  PatternGeometry pattern;           //!< the landing pattern
  DetectorParams detector;           //!< detector tunables
  std::vector<CameraModel> cameras;  //!< cameras in file order
};

//! Reads a camera entry: its name, id and usable field, and the lens and mount
//! of the camera file it names (`camera_file`: <cameras_dir>/<camera_file>.yaml).
CameraModel load_camera(const firmware_bridge::params::ParameterNode& node,
                        const std::filesystem::path& cameras_dir);
//! Reads the whole file, and the camera files it names from models/cameras/ next to
//! its folder; throws firmware_bridge::params::ParameterError naming file and line.
PerceptionConfig load_perception_config(const std::filesystem::path& path);
//! Same from an already parsed document, with the camera files in `cameras_dir`.
PerceptionConfig load_perception_config(const firmware_bridge::params::ParameterNode& root,
                                        const std::filesystem::path& cameras_dir);

}  // namespace autonomy::perception
