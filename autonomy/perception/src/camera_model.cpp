#include "autonomy/perception/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>

namespace autonomy::perception {
namespace {

constexpr double kInvalidPixel = -1e6;
// Normalised image coordinates (x/z, y/z) cannot represent rays at 90 deg and
// beyond, so OpenCV's projections stop short of it.
constexpr double kMaxRepresentableIncidenceRad = 88.0 * M_PI / 180.0;

double usable_incidence(const CameraModel& camera) {
  return std::min(camera.max_incidence_rad, kMaxRepresentableIncidenceRad);
}

// Equidistant distorted angle theta_d(theta) of cv::fisheye.
double fisheye_theta_d(const CameraModel& camera, double theta) {
  const double t2 = theta * theta;
  double poly = 1.0;
  double power = t2;
  for (int i = 0; i < camera.lens.distortion_count(); ++i) {
    poly += camera.lens.distortion[static_cast<std::size_t>(i)] * power;
    power *= t2;
  }
  return theta * poly;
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
  std::vector<int> index;
  index.reserve(p_camera.size());
  for (std::size_t i = 0; i < p_camera.size(); ++i) {
    const cv::Point3d& p = p_camera[i];
    const double n = std::sqrt(p.dot(p));
    if (n > 0.0 && p.z > cos_max * n) index.push_back(static_cast<int>(i));
  }
  if (index.empty()) return;
  std::vector<cv::Point2d> out;
  if (camera.lens.type == LensType::equidistant) {
    std::vector<cv::Point2d> normalised;
    normalised.reserve(index.size());
    for (int i : index)
      normalised.emplace_back(p_camera[i].x / p_camera[i].z, p_camera[i].y / p_camera[i].z);
    cv::fisheye::distortPoints(normalised, out, camera.K(), camera.D());
  } else {
    std::vector<cv::Point3d> valid;
    valid.reserve(index.size());
    for (int i : index) valid.push_back(p_camera[i]);
    cv::projectPoints(valid, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera.K(), camera.D(), out);
  }
  for (std::size_t j = 0; j < index.size(); ++j) pixels[index[j]] = out[j];
}

void unproject_pixels(const CameraModel& camera, const std::vector<cv::Point2d>& pixels,
                      std::vector<Eigen::Vector3d>& rays_camera) {
  rays_camera.assign(pixels.size(), Eigen::Vector3d::Zero());
  if (pixels.empty()) return;
  const double max_incidence = usable_incidence(camera);
  std::vector<cv::Point2d> normalised;
  if (camera.lens.type == LensType::equidistant) {
    cv::fisheye::undistortPoints(pixels, normalised, camera.K(), camera.D());
  } else {
    cv::undistortPoints(
        pixels, normalised, camera.K(), camera.D(), cv::noArray(), cv::noArray(),
        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 40, 1e-12));
  }
  const double theta_d_max = fisheye_theta_d(camera, max_incidence);
  const double cos_max = std::cos(max_incidence);
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    if (camera.lens.type == LensType::equidistant) {
      // Past theta_d_max OpenCV's inversion folds back; reject before it does.
      const double xd = (pixels[i].x - camera.lens.cx_px) / camera.lens.fx_px;
      const double yd = (pixels[i].y - camera.lens.cy_px) / camera.lens.fy_px;
      if (std::hypot(xd, yd) > theta_d_max) continue;
    }
    const Eigen::Vector3d ray = Eigen::Vector3d(normalised[i].x, normalised[i].y, 1.0).normalized();
    if (!ray.allFinite() || ray.z() < cos_max) continue;
    rays_camera[i] = ray;
  }
}

}  // namespace autonomy::perception
