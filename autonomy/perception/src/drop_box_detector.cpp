#include "autonomy/perception/drop_box_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "autonomy/perception/ground_frame.hpp"
#include "firmware_bridge/params/parameter_file.hpp"

namespace autonomy::perception {

using firmware_bridge::params::ParameterNode;

DropBoxDetector::DropBoxDetector(const CameraModel& camera, DropBoxConfig config)
    : camera_(camera), config_(std::move(config)), finder_(config_.finder), transform_(camera) {}

std::optional<DropBoxDetection> DropBoxDetector::detect(const cv::Mat& image,
                                                        const Eigen::Quaterniond& q_ground_body,
                                                        double height_m) {
  if (image.empty() || image.depth() != CV_8U || image.cols != camera_.width_px() ||
      image.rows != camera_.height_px())
    throw std::invalid_argument("drop box: expects an 8-bit image of the camera's size");
  if (!std::isfinite(height_m) || !q_ground_body.coeffs().allFinite() || q_ground_body.norm() < 0.5)
    return std::nullopt;
  const Eigen::Quaterniond q = q_ground_body.normalized();
  if (body_tilt_rad(q) > config_.max_tilt_rad) return std::nullopt;
  const GroundAlignedFrame frame = make_ground_frame(camera_, q, height_m, config_.rim_height_m);
  const double below_m = frame.height_m;
  if (!(below_m > 0.3)) return std::nullopt;
  below_m_ = below_m;
  const double r_m = std::min(config_.finder.size_x_m, config_.finder.size_y_m);
  const double s = transform_.scale_for(below_m, r_m, config_.finder.target_box_px);
  transform_.transform(image, frame, s, view_);
  // The walls' parallax: their feet, on the ground, appear nearer the nadir than the rim.
  DropBoxView walls;
  const Eigen::Vector2d nadir = view_.to_pixel(Eigen::Vector2d::Zero(), below_m);
  walls.nadir_px = cv::Point2d(nadir.x(), nadir.y());
  walls.wall_parallax = config_.rim_height_m / (below_m + config_.rim_height_m);
  const std::optional<DropBoxCandidate> c =
      finder_.find(view_.image, view_.px_per_m(below_m), view_.valid, walls);
  if (!c) return std::nullopt;

  DropBoxDetection d;
  d.corners_rel_ground_m = corners_rel_ground_m(*c);
  const Eigen::Vector2d centre = view_.to_plane(c->centre_px.x, c->centre_px.y, below_m);
  d.p_rel_ground_m = frame.to_ground_relative(centre.x(), centre.y(), below_m);
  const Eigen::Vector3d side = d.corners_rel_ground_m[1] - d.corners_rel_ground_m[0];
  d.yaw_ground_rad =
      std::fmod(std::atan2(side.y(), side.x()) + 2 * std::numbers::pi, std::numbers::pi);
  d.size_x_m = c->size_x_m;
  d.size_y_m = c->size_y_m;
  d.score = c->score;
  const Eigen::Vector3d v = frame.camera_from_ground_relative(d.p_rel_ground_m);
  std::vector<cv::Point2d> px;
  project_points(camera_, {cv::Point3d(v.x(), v.y(), v.z())}, px);
  d.center_px = px.front();
  return d;
}

std::array<Eigen::Vector3d, 4> DropBoxDetector::corners_rel_ground_m(
    const DropBoxCandidate& c) const {
  std::array<Eigen::Vector3d, 4> out;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d xy = view_.to_plane(c.corners_px[i].x, c.corners_px[i].y, below_m_);
    out[i] = view_.frame.to_ground_relative(xy.x(), xy.y(), below_m_);
  }
  return out;
}

DropBoxConfig load_drop_box_config(const std::filesystem::path& path) {
  const ParameterNode root = ParameterNode::load_file(path);
  DropBoxConfig cfg;
  cfg.finder = load_drop_box_params(root);
  const ParameterNode view = root.child("view");
  cfg.rim_height_m = view.number("rim_height_m", 0.0, 5.0);
  cfg.max_tilt_rad = view.number("max_tilt_deg", 0.0, 89.0) * std::numbers::pi / 180.0;
  return cfg;
}

}  // namespace autonomy::perception
