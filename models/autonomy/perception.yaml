# Landing-pattern perception (paper Sec. 4.1; shared/spec/mbzirc2017.md).
# Read by autonomy_perception (load_perception_config). Frames: body FRD, ground NED,
# camera x right / y down / z along the optical axis. Each parameter carries
# value, unit, min, max, description (linted by tests/params).

pattern:
  platform_side_m: {value: 1.5, unit: m, min: 0.5, max: 5.0, description: side of the white square platform (assumed)}
  ring_outer_diameter_m: {value: 1.3, unit: m, min: 0.2, max: 5.0, description: outer diameter of the black ring (assumed)}
  line_width_m: {value: 0.05, unit: m, min: 0.01, max: 0.5, description: width of the ring and of both cross lines (assumed)}
  height_above_ground_m: {value: 1.7, unit: m, min: 0.0, max: 5.0, description: height of the pattern plane above the ground (paper about 1.7 m; draft rules 1.5 m)}

# The cameras perception uses. Lens (model, intrinsics, distortion, resolution) and
# mount come from the camera file named here, models/cameras/<camera_file>.yaml,
# the same description the rig renders with (firmware_bridge/camera_model; that
# file's body frame is FLU, perception turns the mount into body FRD).
cameras:
  - name: bottom
    id: {value: 0, unit: "1", min: 0, max: 15, description: camera id carried by detections}
    camera_file: landing_bottom
    field_of_view_deg: {value: 195.0, unit: deg, min: 10, max: 220, description: "full apex angle of the rays perception uses (at most the lens's, 2 max_half_angle_deg of the camera file; beyond 176 deg the 88 deg limit of normalised coordinates applies)"}
  - name: front
    id: {value: 1, unit: "1", min: 0, max: 15, description: camera id carried by detections}
    camera_file: landing_front
    field_of_view_deg: {value: 100.0, unit: deg, min: 10, max: 220, description: "full apex angle of the rays perception uses (the image corners are at 96 deg; the lens's field is 120 deg)"}

detector:
  rho_target_px: {value: 60, unit: px, min: 10, max: 400, description: "desired pattern diameter in the bird's-eye image (paper rho)"}
  rho_min_px: {value: 20, unit: px, min: 4, max: 200, description: pattern diameter in the source image below which a region is not searched (paper rho_min)}
  min_line_width_px: {value: 2.0, unit: px, min: 1.0, max: 20, description: "the bird's-eye scale is raised so the pattern line is at least this wide"}
  grid_stride_px: {value: 16, unit: px, min: 2, max: 128, description: stride k of the source-image grid used to find the region with enough resolution}
  max_range_m: {value: 40.0, unit: m, min: 1, max: 500, description: horizontal distance beyond which the ground is not searched}
  min_depression_deg: {value: 3.0, unit: deg, min: 0.1, max: 45, description: rays closer than this to the horizon are treated as above the ground}
  region_outside_penalty: {value: 0.05, unit: "1", min: 0.0, max: 10.0, description: "cost of a region cell without enough resolution, relative to the gain of one with enough, in the rectangle search"}
  region_max_cells: {value: 64, unit: "1", min: 8, max: 512, description: cells per side of the ground grid used for the region rectangle}
  max_birdseye_pixels: {value: 1200000, unit: px, min: 10000, max: 20000000, description: "cap on the bird's-eye image area (the rectangle is shrunk around its best part)"}
  map_node_stride_px: {value: 8, unit: px, min: 1, max: 64, description: "stride of the exactly projected remap nodes; pixels between are bilinear"}
  gradient_quantile: {value: 0.08, unit: "1", min: 0.001, max: 0.5, description: fraction of bird's-eye pixels with the largest Sobel magnitude that enter the symmetry search}
  min_gradient_l1: {value: 60, unit: "1", min: 1, max: 2040, description: smallest |gx|+|gy| (3x3 Sobel on 8-bit) that enters the symmetry search}
  line_search_slack_px: {value: 1.6, unit: px, min: 0.5, max: 10, description: the line search runs over line width plus/minus this}
  opposite_gradient_cos: {value: 0.85, unit: "1", min: 0.0, max: 1.0, description: a partner pixel needs cos(angle to the reversed gradient) above this}
  height_uncertainty_m: {value: 0.5, unit: m, min: 0.0, max: 10, description: "absolute error of the height input (barometer after the visual correction) the ring search also allows for: dominates close to the pattern (assumed)"}
  radius_tolerance: {value: 0.25, unit: "1", min: 0.01, max: 0.9, description: relative ring radius range searched by the circular Hough transform (height uncertainty)}
  circle_min_support: {value: 0.30, unit: "1", min: 0.01, max: 2.0, description: circle Hough peak needed relative to the votes of a complete ring}
  max_circle_candidates: {value: 6, unit: "1", min: 1, max: 64, description: circle hypotheses checked per frame}
  line_angle_bin_deg: {value: 5.0, unit: deg, min: 0.25, max: 10, description: angle bin of the line Hough transform}
  line_max_offset_px: {value: 4.0, unit: px, min: 0.5, max: 20, description: largest distance of a cross line from the circle hypothesis centre}
  line_min_support: {value: 0.14, unit: "1", min: 0.01, max: 2.0, description: line Hough peak needed relative to the votes of a complete cross arm pair}
  perpendicular_tolerance_deg: {value: 8.0, unit: deg, min: 0.5, max: 45, description: allowed deviation of the two cross lines from perpendicular}
  ring_min_support: {value: 0.35, unit: "1", min: 0.0, max: 2.0, description: ring votes relative to a complete ring needed to measure the height from the ring}
  min_confidence: {value: 0.70, unit: "1", min: 0.0, max: 1.0, description: overlay agreement (balanced accuracy) needed for a detection}
  overlay_edge_band_px: {value: 0.9, unit: px, min: 0.0, max: 10, description: "overlay: bird's-eye pixels this close to an expected edge of the pattern are mixed and not compared"}
  overlay_band_max_line_share: {value: 0.333333333333, unit: "1", min: 0.0, max: 0.5, description: "overlay: the edge band is at most this share of the line width, so that a thin line keeps a dark core (a 0.9 px band left none below 1.8 px)"}
  track_confidence: {value: 0.85, unit: "1", min: 0.0, max: 1.0, description: confidence that switches to tracking mode}
  track_window_margin_m: {value: 1.0, unit: m, min: 0.0, max: 20, description: tracking window half size beyond the platform half side}
  track_max_misses: {value: 3, unit: frames, min: 1, max: 1000, description: frames without a detection before falling back to full detection}
  min_height_above_pattern_m: {value: 0.4, unit: m, min: 0.05, max: 10, description: below this camera height above the pattern plane nothing is detected}
