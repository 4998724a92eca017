#include "autonomy/perception/camera_model.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy::perception {
namespace {

constexpr double kInvalidPixel = -1e6;
// The detector works with normalised image coordinates (x/z, y/z) in places,
// which cannot represent rays at 90 deg and beyond: it stops short of it.
constexpr double kMaxRepresentableIncidenceRad = 88.0 * M_PI / 180.0;

double usable_incidence(const CameraModel& camera) {
  return std::min(camera.max_incidence_rad, kMaxRepresentableIncidenceRad);
}

}  // namespace

cv::Matx33d CameraModel::K() const {
  return {lens.fx_px, 0.0, lens.cx_px, 0.0, lens.fy_px, lens.cy_px, 0.0, 0.0, 1.0};
}

cv::Mat CameraModel::D() const {
  const int n = lens.distortion_count();
  cv::Mat d(1, n, CV_64F);
  for (int i = 0; i < n; ++i) d.at<double>(0, i) = lens.distortion[static_cast<std::size_t>(i)];
  return d;
}

void project_points(const CameraModel& camera, const std::vector<cv::Point3d>& p_camera,
                    std::vector<cv::Point2d>& pixels) {
  pixels.assign(p_camera.size(), cv::Point2d(kInvalidPixel, kInvalidPixel));
  const double cos_max = std::cos(usable_incidence(camera));
  for (std::size_t i = 0; i < p_camera.size(); ++i) {
    const cv::Point3d& p = p_camera[i];
    const double n = std::sqrt(p.dot(p));
    if (!(n > 0.0 && p.z > cos_max * n)) continue;
    if (const auto px = camera.lens.project(Eigen::Vector3d(p.x, p.y, p.z))) {
      pixels[i] = cv::Point2d(px->x(), px->y());
    }
  }
}

void unproject_pixels(const CameraModel& camera, const std::vector<cv::Point2d>& pixels,
                      std::vector<Eigen::Vector3d>& rays_camera) {
  rays_camera.assign(pixels.size(), Eigen::Vector3d::Zero());
  const double cos_max = std::cos(usable_incidence(camera));
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const auto ray = camera.lens.unproject(Eigen::Vector2d(pixels[i].x, pixels[i].y));
    if (!ray || !ray->allFinite() || ray->z() < cos_max) continue;
    rays_camera[i] = *ray;
  }
}

}  // namespace autonomy::perception
