#include "synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace perception_test {

using autonomy::perception::CameraModel;
using autonomy::perception::LensType;
using autonomy::perception::PatternGeometry;

namespace {

constexpr double kWhite = 235;
constexpr double kBlack = 30;
constexpr double kPaint = 245;
constexpr int kSamplesPerPixel = 3;  // per axis
constexpr double kMaxSamples = 6e6;  // per object

// Grey level of a point in object coordinates, or none where the object is transparent.
std::optional<double> shade(const PlanarObject& o, const PatternGeometry& g, double x, double y) {
  switch (o.kind) {
    case PlanarObject::Kind::kLandingPattern: {
      const double half = 0.5 * g.platform_side_m;
      if (std::fabs(x) > half || std::fabs(y) > half) return std::nullopt;
      const double r = std::hypot(x, y);
      const double ro = g.outer_radius_m();
      const double ri = ro - g.line_width_m;
      if (r <= ro && r >= ri) return kBlack;
      if (r < ri &&
          (std::fabs(x) <= 0.5 * g.line_width_m || std::fabs(y) <= 0.5 * g.line_width_m)) {
        return kBlack;
      }
      return kWhite;
    }
    case PlanarObject::Kind::kPaintedLine:
      if (std::fabs(x) > 0.5 * o.length_m || std::fabs(y) > 0.5 * o.width_m) return std::nullopt;
      return kPaint;
    case PlanarObject::Kind::kRing: {
      const double r = std::hypot(x, y);
      const double disk = o.outer_radius_m + 0.1;
      if (r > disk) return std::nullopt;
      const double ri = o.outer_radius_m - o.width_m;
      if (o.ring && r <= o.outer_radius_m && r >= ri) return kBlack;
      if (o.crossed && r < ri &&
          (std::fabs(x) <= 0.5 * o.width_m || std::fabs(y) <= 0.5 * o.width_m)) {
        return kBlack;
      }
      return kWhite;
    }
  }
  return std::nullopt;
}

double half_extent(const PlanarObject& o, const PatternGeometry& g) {
  switch (o.kind) {
    case PlanarObject::Kind::kLandingPattern:
      return 0.5 * std::sqrt(2.0) * g.platform_side_m;
    case PlanarObject::Kind::kPaintedLine:
      return 0.5 * std::hypot(o.length_m, o.width_m);
    case PlanarObject::Kind::kRing:
      return o.outer_radius_m + 0.1;
  }
  return 1.0;
}

struct CameraPose {
  Eigen::Matrix3d R_camera_ground;
  Eigen::Vector3d p_ground_camera_m;
};

CameraPose camera_pose(const CameraModel& camera, const BodyPose& pose) {
  const Eigen::Matrix3d R_ground_body = pose.q_ground_body.normalized().toRotationMatrix();
  CameraPose c;
  c.R_camera_ground = (R_ground_body * camera.R_body_camera).transpose();
  c.p_ground_camera_m = pose.p_ground_body_m + R_ground_body * camera.p_body_camera_m;
  return c;
}

// OpenCV projection of camera-frame points; entries behind the lens stay at -1.
void project(const CameraModel& camera, const std::vector<cv::Point3d>& pts,
             std::vector<cv::Point2d>& px) {
  px.assign(pts.size(), cv::Point2d(-1, -1));
  std::vector<cv::Point3d> in;
  std::vector<std::size_t> idx;
  const double cos_max = std::cos(std::min(camera.max_incidence_rad, 88.0 * M_PI / 180.0));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const double n = std::sqrt(pts[i].dot(pts[i]));
    if (pts[i].z > cos_max * n) {
      in.push_back(pts[i]);
      idx.push_back(i);
    }
  }
  if (in.empty()) return;
  std::vector<cv::Point2d> out;
  const cv::Vec3d zero(0, 0, 0);
  if (camera.lens.type == LensType::equidistant) {
    cv::fisheye::projectPoints(in, out, zero, zero, camera.K(), camera.D());
  } else {
    cv::projectPoints(in, zero, zero, camera.K(), camera.D(), out);
  }
  for (std::size_t j = 0; j < idx.size(); ++j) px[idx[j]] = out[j];
}

void draw_object(const CameraModel& camera, const CameraPose& cp, const PatternGeometry& g,
                 const PlanarObject& o, double gain, cv::Mat& sum, cv::Mat& count) {
  const double ext = half_extent(o, g);
  const Eigen::Vector3d centre(o.centre_ned_m.x(), o.centre_ned_m.y(), -o.plane_height_m);
  const Eigen::Vector3d c_cam = cp.R_camera_ground * (centre - cp.p_ground_camera_m);
  const double dist = c_cam.norm() - ext;
  if (c_cam.norm() <= 0) return;
  const double f = std::max(camera.lens.fx_px, camera.lens.fy_px);
  // Finest pixel footprint: the nearest point at the lens's largest magnification.
  double step = std::max(dist, 0.05) / (f * kSamplesPerPixel * 1.5);
  const double n_side = 2 * ext / step;
  if (n_side * n_side > kMaxSamples) step = 2 * ext / std::sqrt(kMaxSamples);
  const int n = static_cast<int>(std::ceil(2 * ext / step));
  const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
  std::vector<cv::Point3d> pts;
  std::vector<float> values;
  pts.reserve(static_cast<std::size_t>(n) * 4);
  for (int j = 0; j < n; ++j) {
    pts.clear();
    values.clear();
    const double y = -ext + (j + 0.5) * step;
    for (int i = 0; i < n; ++i) {
      const double x = -ext + (i + 0.5) * step;
      const auto v = shade(o, g, x, y);
      if (!v) continue;
      const Eigen::Vector3d p_ground(centre.x() + c * x - s * y, centre.y() + s * x + c * y,
                                     centre.z());
      const Eigen::Vector3d p = cp.R_camera_ground * (p_ground - cp.p_ground_camera_m);
      pts.emplace_back(p.x(), p.y(), p.z());
      values.push_back(static_cast<float>(gain * *v));
    }
    std::vector<cv::Point2d> px;
    project(camera, pts, px);
    for (std::size_t k = 0; k < px.size(); ++k) {
      const int u = static_cast<int>(std::lround(px[k].x));
      const int v = static_cast<int>(std::lround(px[k].y));
      if (px[k].x < 0 || u < 0 || v < 0 || u >= camera.width_px() || v >= camera.height_px())
        continue;
      sum.at<float>(v, u) += values[k];
      count.at<float>(v, u) += 1.0f;
    }
  }
}

}  // namespace

PlanarObject landing_pattern(const PatternGeometry& geometry, const Eigen::Vector2d& centre_ned_m,
                             double yaw_rad) {
  PlanarObject o;
  o.kind = PlanarObject::Kind::kLandingPattern;
  o.centre_ned_m = centre_ned_m;
  o.yaw_rad = yaw_rad;
  o.plane_height_m = geometry.height_above_ground_m;
  return o;
}

Eigen::Quaterniond attitude(double roll_rad, double pitch_rad, double yaw_rad) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()));
}

cv::Mat render(const CameraModel& camera, const BodyPose& pose, const PatternGeometry& geometry,
               const std::vector<PlanarObject>& objects, const RenderOptions& options) {
  cv::RNG rng(options.seed);
  const cv::Size size(camera.width_px(), camera.height_px());
  // Sand: blobs of a few scales, grain, glints.
  cv::Mat ground(size, CV_32FC1, cv::Scalar(options.sand_mean));
  for (int scale : {64, 16, 4}) {
    cv::Mat low(size.height / scale + 2, size.width / scale + 2, CV_32FC1);
    rng.fill(low, cv::RNG::NORMAL, 0.0, options.sand_contrast * (scale == 4 ? 0.5 : 1.0));
    cv::Mat up;
    cv::resize(low, up, cv::Size(low.cols * scale, low.rows * scale), 0, 0, cv::INTER_CUBIC);
    ground += up(cv::Rect(0, 0, size.width, size.height));
  }
  cv::Mat grain(size, CV_32FC1);
  rng.fill(grain, cv::RNG::NORMAL, 0.0, options.grain_sigma);
  ground += grain;
  for (int i = 0; i < options.glints; ++i) {
    ground.at<float>(rng.uniform(0, size.height), rng.uniform(0, size.width)) = 255.0f;
  }

  cv::Mat sum(size, CV_32FC1, cv::Scalar(0)), count(size, CV_32FC1, cv::Scalar(0));
  const CameraPose cp = camera_pose(camera, pose);
  for (const auto& o : objects) {
    draw_object(camera, cp, geometry, o, options.object_gain, sum, count);
  }
  for (int v = 0; v < size.height; ++v) {
    for (int u = 0; u < size.width; ++u) {
      const float n = count.at<float>(v, u);
      if (n > 0) ground.at<float>(v, u) = sum.at<float>(v, u) / n;
    }
  }
  cv::GaussianBlur(ground, ground, cv::Size(0, 0), options.blur_sigma_px);
  cv::Mat noise(size, CV_32FC1);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, options.noise_sigma);
  ground += noise;
  cv::Mat out;
  ground.convertTo(out, CV_8UC1);
  return out;
}

cv::Point2d project_ground_point(const CameraModel& camera, const BodyPose& pose,
                                 const Eigen::Vector3d& p_ground_m) {
  const CameraPose cp = camera_pose(camera, pose);
  const Eigen::Vector3d p = cp.R_camera_ground * (p_ground_m - cp.p_ground_camera_m);
  std::vector<cv::Point2d> px;
  project(camera, {cv::Point3d(p.x(), p.y(), p.z())}, px);
  return px[0];
}

std::string repository_root() {
  const char* env = std::getenv("HILRIG_SOURCE_DIR");
  return env ? env : HILRIG_SOURCE_DIR_DEFAULT;
}

autonomy::perception::PerceptionConfig repository_config() {
  return autonomy::perception::load_perception_config(repository_root() +
                                                      "/models/autonomy/perception.yaml");
}

}  // namespace perception_test
