#include "autonomy/perception/scaled_birds_eye.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "autonomy/perception/birds_eye.hpp"

namespace autonomy::perception {

namespace {
// The largest bird's-eye image, against the table (a flat view would be unbounded).
constexpr double kMaxAreaOverTable = 2.0;

cv::Mat undistortion_table(const CameraModel& camera, const cv::Matx33d& K_g, cv::Size size) {
  cv::Mat map_x, map_y, table;
  if (camera.lens.type == LensType::equidistant) {
    cv::fisheye::initUndistortRectifyMap(camera.K(), camera.D(), cv::Matx33d::eye(), K_g, size,
                                         CV_32FC1, map_x, map_y);
  } else {
    cv::initUndistortRectifyMap(camera.K(), camera.D(), cv::Matx33d::eye(), K_g, size, CV_32FC1,
                                map_x, map_y);
  }
  cv::merge(std::vector<cv::Mat>{map_x, map_y}, table);
  return table;
}

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
  return cv::Matx33d(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                     m(2, 2));
}
}  // namespace

ScaledBirdsEyeTransform::ScaledBirdsEyeTransform(const CameraModel& camera) : camera_(camera) {
  // The source image's border, every 8 px, as camera rays (OpenCV's undistortion).
  std::vector<cv::Point2d> border;
  const int w = camera.width_px(), h = camera.height_px();
  for (int u = 0; u < w; u += 8) border.insert(border.end(), {{u + 0.0, 0.0}, {u + 0.0, h - 1.0}});
  for (int v = 0; v < h; v += 8) border.insert(border.end(), {{0.0, v + 0.0}, {w - 1.0, v + 0.0}});
  border.emplace_back(w - 1.0, h - 1.0);
  unproject_pixels(camera, border, border_rays_);
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  for (const Eigen::Vector3d& r : border_rays_) {
    if (r.z() < 0.05) continue;  // beyond what a pinhole table can hold
    x0 = std::min(x0, r.x() / r.z()), x1 = std::max(x1, r.x() / r.z());
    y0 = std::min(y0, r.y() / r.z()), y1 = std::max(y1, r.y() / r.z());
  }
  const double f = camera.K()(0, 0);
  for (int k = 0; k < kScales; ++k) {
    const double s = 0.1 * (k + 1), fs = f * s;
    const cv::Size size(static_cast<int>(std::ceil((x1 - x0) * fs)) + 2,
                        static_cast<int>(std::ceil((y1 - y0) * fs)) + 2);
    K_table_[k] = cv::Matx33d(fs, 0, -x0 * fs + 0.5, 0, fs, -y0 * fs + 0.5, 0, 0, 1);
    tables_[k] = undistortion_table(camera, K_table_[k], size);
  }
}

double ScaledBirdsEyeTransform::scale_for(double h_m, double r_m, double target_px) const {
  const double f = camera_.K()(0, 0);
  double s = target_px * h_m / (r_m * f);
  if (!std::isfinite(s)) s = 1.0;
  s = std::clamp(s, 0.1, 1.0);
  return std::round(s * 10.0) / 10.0;
}

int ScaledBirdsEyeTransform::scale_index(double s) {
  return std::clamp(static_cast<int>(std::lround(s * 10.0)) - 1, 0, kScales - 1);
}

cv::Rect ScaledBirdsEyeTransform::view_rect(const GroundAlignedFrame& frame, double s,
                                            const cv::Rect2d* window) const {
  const int k = scale_index(s);
  const double fs = K_table_[k](0, 0);
  // What the source shows of the plane, in normalised aligned coordinates.
  const double min_z = std::cos(max_view_angle_rad);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const Eigen::Vector3d& r : border_rays_) {
    const Eigen::Vector3d a = frame.R_camera_aligned.transpose() * r;
    if (a.z() < min_z * a.norm()) {
      // Flatter than the cut: the view reaches the cut's circle in that direction.
      const Eigen::Vector2d d = a.head<2>().normalized() * std::tan(max_view_angle_rad);
      x0 = std::min(x0, d.x()), x1 = std::max(x1, d.x()), y0 = std::min(y0, d.y()),
      y1 = std::max(y1, d.y());
      continue;
    }
    x0 = std::min(x0, a.x() / a.z()), x1 = std::max(x1, a.x() / a.z());
    y0 = std::min(y0, a.y() / a.z()), y1 = std::max(y1, a.y() / a.z());
  }
  if (window) {
    x0 = std::max(x0, window->x), x1 = std::min(x1, window->x + window->width);
    y0 = std::max(y0, window->y), y1 = std::min(y1, window->y + window->height);
  }
  // Cap the area (a strongly tilted view's far side), keeping the nadir's side.
  const double table_area = static_cast<double>(tables_[k].total());
  const double area = (x1 - x0) * (y1 - y0) * fs * fs;
  if (area > kMaxAreaOverTable * table_area) {
    const double shrink = std::sqrt(kMaxAreaOverTable * table_area / area);
    x0 *= shrink, x1 *= shrink, y0 *= shrink, y1 *= shrink;
  }
  const int u0 = static_cast<int>(std::floor(x0 * fs)), v0 = static_cast<int>(std::floor(y0 * fs));
  const int width = std::max(1, static_cast<int>(std::ceil(x1 * fs)) - u0 + 1);
  const int height = std::max(1, static_cast<int>(std::ceil(y1 * fs)) - v0 + 1);
  return {u0, v0, width, height};
}

void ScaledBirdsEyeTransform::transform(const cv::Mat& source, const GroundAlignedFrame& frame,
                                        double s, ScaledBirdsEye& out, const cv::Rect2d* window) {
  if (source.cols != camera_.width_px() || source.rows != camera_.height_px())
    throw std::invalid_argument("bird's-eye: the image is not the camera's size");
  const int k = scale_index(s);
  const double fs = K_table_[k](0, 0);
  const cv::Rect view = view_rect(frame, s, window);
  const int u0 = view.x, v0 = view.y, width = view.width, height = view.height;

  out.scale = 0.1 * (k + 1);
  out.focal_px = fs;
  out.offset_u_px = u0;
  out.offset_v_px = v0;
  out.frame = frame;

  // Bird's-eye pixel -> aligned ray -> camera ray -> pixel of the table's pinhole camera,
  // then the table's source pixel, exactly at nodes every kNodeStride pixels; cv::remap's
  // fixed-point maps are filled bilinearly between them.
  const cv::Matx33d K_b(fs, 0, -u0, 0, fs, -v0, 0, 0, 1);
  const cv::Matx33d H = K_table_[k] * to_cv(frame.R_camera_aligned) * K_b.inv();
  const cv::Mat& table = tables_[k];
  const int nu = (width - 1) / kNodeStride + 2, nv = (height - 1) / kNodeStride + 2;
  nodes_.resize(static_cast<std::size_t>(nu) * nv);
  ok_.resize(nodes_.size());
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const std::size_t n = static_cast<std::size_t>(j) * nu + i;
      const cv::Vec3d t = H * cv::Vec3d(i * kNodeStride, j * kNodeStride, 1.0);
      ok_[n] = 0;
      // Rays behind the camera would divide into real table pixels: refuse them.
      if (!(t[2] > 1e-6)) continue;
      const double x = t[0] / t[2], y = t[1] / t[2];
      if (!(x >= 0 && y >= 0 && x < table.cols - 1 && y < table.rows - 1)) continue;
      const int ix = static_cast<int>(x), iy = static_cast<int>(y);
      const float fx = static_cast<float>(x - ix), fy = static_cast<float>(y - iy);
      const cv::Vec2f* r0 = table.ptr<cv::Vec2f>(iy) + ix;
      const cv::Vec2f* r1 = table.ptr<cv::Vec2f>(iy + 1) + ix;
      const cv::Vec2f p =
          (r0[0] * (1 - fx) + r0[1] * fx) * (1 - fy) + (r1[0] * (1 - fx) + r1[1] * fx) * fy;
      if (!(p[0] > -4.0f * kNodeStride && p[1] > -4.0f * kNodeStride &&
            p[0] < source.cols + 4.0f * kNodeStride && p[1] < source.rows + 4.0f * kNodeStride))
        continue;
      nodes_[n] = cv::Point2f(p[0], p[1]);
      ok_[n] = 1;
    }
  fill_remap_from_nodes(nodes_, ok_, nu, nv, kNodeStride, width, height, map_xy_, map_frac_);
  cv::remap(source, out.image, map_xy_, map_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
  // Valid: the whole bilinear footprint inside the source image.
  cv::inRange(map_xy_, cv::Scalar(0, 0), cv::Scalar(source.cols - 2, source.rows - 2), out.valid);
}

}  // namespace autonomy::perception
