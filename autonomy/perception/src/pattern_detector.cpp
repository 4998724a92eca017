#include "autonomy/perception/pattern_detector.hpp"

#include <algorithm>
#include <cmath>

#include "autonomy/perception/ground_frame.hpp"
#include "autonomy/perception/pattern_fit.hpp"

namespace autonomy::perception {
namespace {

// Each ring pixel gets about two votes, one from each of its edges.
constexpr double kVotesPerRingPixel = 2.0;

bool valid_input(const cv::Mat& image, const CameraModel& camera, const Eigen::Quaterniond& q,
                 double height_m) {
  if (image.empty() || image.type() != CV_8UC1) return false;
  if (image.cols != camera.width_px() || image.rows != camera.height_px()) return false;
  if (!q.coeffs().allFinite() || q.norm() < 0.5 || q.norm() > 2.0) return false;
  return std::isfinite(height_m);
}

}  // namespace

PatternDetector::PatternDetector(CameraModel camera, PatternGeometry pattern, DetectorParams params)
    : camera_(std::move(camera)), pattern_(pattern), params_(params) {}

void PatternDetector::reset() {
  tracking_ = false;
  misses_ = 0;
}

void PatternDetector::miss() {
  if (!tracking_) return;
  if (++misses_ >= params_.track_max_misses) {
    tracking_ = false;
    misses_ = 0;
    ++stats_.track_losses;
  }
}

void PatternDetector::cap_area(PlaneRect& rect, double scale) const {
  const double area_px = rect.width_m() * rect.height_m() * scale * scale;
  if (area_px <= params_.max_birdseye_pixels) return;
  // Shrink about the point nearest below the camera: the best resolution is there.
  const double f = std::sqrt(params_.max_birdseye_pixels / area_px);
  const double ax = std::clamp(0.0, rect.x0_m, rect.x1_m);
  const double ay = std::clamp(0.0, rect.y0_m, rect.y1_m);
  rect.x0_m = ax - (ax - rect.x0_m) * f;
  rect.x1_m = ax + (rect.x1_m - ax) * f;
  rect.y0_m = ay - (ay - rect.y0_m) * f;
  rect.y1_m = ay + (rect.y1_m - ay) * f;
}

bool PatternDetector::choose_rect(const GroundAlignedFrame& frame, PlaneRect& rect,
                                  double& rho_px) {
  const double rho_line =
      params_.min_line_width_px * pattern_.ring_outer_diameter_m / pattern_.line_width_m;
  if (tracking_) {
    const Eigen::Vector2d c = frame.from_ground_relative(last_p_rel_ground_m_);
    if (!c.allFinite()) return false;
    const double half = 0.5 * pattern_.platform_side_m + params_.track_window_margin_m;
    rect = {c.x() - half, c.y() - half, c.x() + half, c.y() + half};
    rho_px = std::max(params_.rho_target_px, rho_line);
    return true;
  }
  debug_.region = region_finder_.find(camera_, frame, pattern_, params_);
  if (debug_.region.rect.empty()) {
    ++stats_.no_region;
    return false;
  }
  rect = debug_.region.rect;
  rho_px = std::max(std::min(params_.rho_target_px, debug_.region.max_pattern_px), rho_line);
  return true;
}

std::optional<PatternDetection> PatternDetector::detect(const cv::Mat& image, double stamp_s,
                                                        const Eigen::Quaterniond& q_ground_body,
                                                        double height_m) {
  ++stats_.frames;
  debug_ = DetectorDebug{};
  if (!valid_input(image, camera_, q_ground_body, height_m) || !std::isfinite(stamp_s)) {
    ++stats_.bad_inputs;
    return std::nullopt;
  }
  const GroundAlignedFrame frame =
      make_ground_frame(camera_, q_ground_body, height_m, pattern_.height_above_ground_m);
  if (frame.height_m < params_.min_height_above_pattern_m) {
    ++stats_.too_low;
    miss();
    return std::nullopt;
  }
  debug_.tracking = tracking_;
  if (tracking_) ++stats_.tracking_frames;
  PlaneRect rect;
  double rho_px = 0;
  if (!choose_rect(frame, rect, rho_px)) {
    miss();
    return std::nullopt;
  }
  const double scale = rho_px / pattern_.ring_outer_diameter_m;
  cap_area(rect, scale);
  debug_.rect = rect;
  debug_.scale_px_per_m = scale;
  render_birds_eye(image, camera_, frame, rect, scale, params_.map_node_stride_px, view_);

  SymmetryParams sp;
  sp.line_width_px = pattern_.line_width_m * scale;
  sp.slack_px = params_.line_search_slack_px;
  sp.quantile = params_.gradient_quantile;
  sp.min_l1 = params_.min_gradient_l1;
  sp.opposite_cos = params_.opposite_gradient_cos;
  symmetry_.detect(view_.image, sp, votes_);
  debug_.votes = votes_.size();

  const double ring_px = pattern_.ring_mid_radius_m() * scale;
  const double full_ring_votes = kVotesPerRingPixel * 2.0 * M_PI * ring_px;
  // The ring's size follows the true height: the search spans the relative tolerance and,
  // close to the pattern where a barometer's absolute error is a large share of the
  // height, that absolute error.
  const double h = frame.height_m, dh = params_.height_uncertainty_m;
  const double ring_low = std::min(1.0 - params_.radius_tolerance, h / (h + dh));
  const double ring_high = std::max(1.0 + params_.radius_tolerance, h / std::max(h - dh, 0.5 * h));
  circle_hough_.find(votes_, view_.image.size(), ring_px * ring_low, ring_px * ring_high,
                     params_.circle_min_support * full_ring_votes, params_.max_circle_candidates,
                     ring_px, debug_.candidates);

  CrossParams cp;
  cp.arm_radius_px = (pattern_.outer_radius_m() - pattern_.line_width_m) * scale;
  cp.angle_bin_rad = params_.line_angle_bin_rad;
  cp.max_offset_px = params_.line_max_offset_px;
  cp.min_support = params_.line_min_support;
  cp.perpendicular_tol_rad = params_.perpendicular_tolerance_rad;

  std::optional<PatternDetection> best;
  for (const CircleCandidate& cand : debug_.candidates) {
    const CrossFit cross = fit_cross(votes_, {cand.x_px, cand.y_px}, cp);
    debug_.crosses.push_back(cross);
    if (!cross.ok) continue;
    const RingFit ring = fit_ring(votes_, cross.centre_px, ring_px, ring_low, ring_high);
    const bool ring_ok = ring.support >= params_.ring_min_support && ring.radius_px > 0;
    // The ring's apparent size against the expected one corrects the height.
    const double height_ratio = ring_ok ? ring_px / ring.radius_px : 1.0;
    const OverlayScore score =
        overlay_confidence(view_, cross.centre_px, cross.angle_rad, scale / height_ratio, pattern_,
                           {params_.overlay_edge_band_px, params_.overlay_band_max_line_share});
    debug_.scores.push_back(score);
    if (score.confidence < params_.min_confidence) continue;
    if (best && best->confidence >= score.confidence) continue;
    PatternDetection d;
    d.stamp_s = stamp_s;
    d.camera_id = camera_.id;
    d.tracking = tracking_;
    d.confidence = score.confidence;
    d.ring_measured = ring_ok;
    d.camera_height_input_m = frame.height_m;
    d.camera_height_above_pattern_m = frame.height_m * height_ratio;
    const Eigen::Vector2d xy =
        view_.to_plane(cross.centre_px.x(), cross.centre_px.y()) * height_ratio;
    d.p_rel_ground_m = frame.to_ground_relative(xy.x(), xy.y(), d.camera_height_above_pattern_m);
    d.horizontal_distance_m = xy.norm();
    const Eigen::Vector3d dir_ground =
        frame.R_ground_camera * frame.R_camera_aligned *
        Eigen::Vector3d(std::cos(cross.angle_rad), std::sin(cross.angle_rad), 0.0);
    double yaw = std::fmod(std::atan2(dir_ground.y(), dir_ground.x()), 0.5 * M_PI);
    if (yaw < 0) yaw += 0.5 * M_PI;
    d.yaw_ground_rad = yaw;
    best = d;
  }
  if (!best) {
    miss();
    return std::nullopt;
  }
  ++stats_.detections;
  if (best->confidence >= params_.track_confidence) {
    tracking_ = true;
    misses_ = 0;
    last_p_rel_ground_m_ = best->p_rel_ground_m;
  } else {
    // A weak detection keeps the window on the pattern but counts as a miss.
    if (tracking_) last_p_rel_ground_m_ = best->p_rel_ground_m;
    miss();
  }
  return best;
}

}  // namespace autonomy::perception
