#include "firmware_bridge/camera_model/lens.hpp"

#include <Eigen/Dense>
#include <cmath>

namespace firmware_bridge::camera_model {

namespace {
constexpr int kNewtonIterations = 30;
constexpr double kUnprojectTolerancePx = 1e-7;
}  // namespace

double LensModel::fisheye_theta_d(double theta) const {
  const double t2 = theta * theta;
  const auto& k = distortion;
  return theta * (1.0 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

Eigen::Vector2d LensModel::radtan_distort(const Eigen::Vector2d& xy) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const auto& d = distortion;  // k1 k2 p1 p2 k3
  const double radial = 1.0 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  return {x * radial + 2.0 * d[2] * x * y + d[3] * (r2 + 2.0 * x * x),
          y * radial + d[2] * (r2 + 2.0 * y * y) + 2.0 * d[3] * x * y};
}

std::optional<Eigen::Vector2d> LensModel::project(const Eigen::Vector3d& p) const {
  const double r_xy = std::hypot(p.x(), p.y());
  const double theta = std::atan2(r_xy, p.z());
  if (!(theta <= max_half_angle_rad)) return std::nullopt;
  Eigen::Vector2d xd;
  if (type == LensType::equidistant) {
    if (r_xy == 0.0) {
      xd.setZero();
    } else {
      xd = Eigen::Vector2d(p.x(), p.y()) * (fisheye_theta_d(theta) / r_xy);
    }
  } else {
    if (p.z() <= 0.0) return std::nullopt;
    xd = radtan_distort(Eigen::Vector2d(p.x() / p.z(), p.y() / p.z()));
  }
  return Eigen::Vector2d(fx_px * xd.x() + cx_px, fy_px * xd.y() + cy_px);
}

std::optional<Eigen::Vector3d> LensModel::unproject(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d xd((pixel.x() - cx_px) / fx_px, (pixel.y() - cy_px) / fy_px);
  Eigen::Vector3d ray;
  if (type == LensType::equidistant) {
    // Solve theta_d(theta) = |xd| by Newton's method from theta = |xd|.
    const double target = xd.norm();
    double theta = target;
    const auto& k = distortion;
    for (int i = 0; i < kNewtonIterations; ++i) {
      const double t2 = theta * theta;
      const double f = fisheye_theta_d(theta) - target;
      const double df = 1.0 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
      if (df <= 0.0) return std::nullopt;  // the model folds back: no unique ray
      const double step = f / df;
      theta -= step;
      if (std::abs(step) < 1e-14) break;
    }
    if (!(theta >= 0.0 && theta <= max_half_angle_rad)) return std::nullopt;
    const double s = target > 0.0 ? std::sin(theta) / target : 0.0;
    ray = Eigen::Vector3d(xd.x() * s, xd.y() * s, std::cos(theta));
  } else {
    // Solve distort(x) = xd with Newton's method on the 2x2 Jacobian.
    Eigen::Vector2d x = xd;
    for (int i = 0; i < kNewtonIterations; ++i) {
      const double h = 1e-7;
      const Eigen::Vector2d f = radtan_distort(x) - xd;
      Eigen::Matrix2d jac;
      jac.col(0) =
          (radtan_distort(x + Eigen::Vector2d(h, 0)) - radtan_distort(x - Eigen::Vector2d(h, 0))) /
          (2 * h);
      jac.col(1) =
          (radtan_distort(x + Eigen::Vector2d(0, h)) - radtan_distort(x - Eigen::Vector2d(0, h))) /
          (2 * h);
      if (std::abs(jac.determinant()) < 1e-12) return std::nullopt;
      const Eigen::Vector2d step = jac.inverse() * f;
      x -= step;
      if (step.squaredNorm() < 1e-28) break;
    }
    ray = Eigen::Vector3d(x.x(), x.y(), 1.0).normalized();
  }
  // Accept only rays that project back onto the pixel (a converged, unique inverse).
  const auto back = project(ray);
  if (!back || (*back - pixel).norm() > kUnprojectTolerancePx * std::max(1.0, fx_px)) {
    return std::nullopt;
  }
  return ray;
}

bool LensModel::in_image(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.x() < width_px - 0.5 && pixel.y() >= -0.5 &&
         pixel.y() < height_px - 0.5;
}

LensModel LensModel::scaled(double factor) const {
  LensModel out = *this;
  out.width_px = static_cast<int>(std::lround(width_px * factor));
  out.height_px = static_cast<int>(std::lround(height_px * factor));
  out.fx_px = fx_px * factor;
  out.fy_px = fy_px * factor;
  // Pixel centres sit at integers, so the image edge is at -0.5: scale about it.
  out.cx_px = (cx_px + 0.5) * factor - 0.5;
  out.cy_px = (cy_px + 0.5) * factor - 0.5;
  return out;
}

}  // namespace firmware_bridge::camera_model
