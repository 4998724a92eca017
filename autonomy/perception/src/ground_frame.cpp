#include "autonomy/perception/ground_frame.hpp"

#include <algorithm>
#include <cmath>

namespace autonomy::perception {

bool GroundAlignedFrame::to_plane(const Eigen::Vector3d& ray_camera, double min_sin,
                                  Eigen::Vector2d& xy_m) const {
  const Eigen::Vector3d a = R_camera_aligned.transpose() * ray_camera;
  const double n = a.norm();
  if (n <= 0.0 || a.z() < min_sin * n) return false;
  xy_m = Eigen::Vector2d(a.x(), a.y()) * (height_m / a.z());
  return true;
}

Eigen::Vector3d GroundAlignedFrame::to_ground_relative(double x_m, double y_m,
                                                       double height_above_m) const {
  const Eigen::Vector3d v_camera = R_camera_aligned * Eigen::Vector3d(x_m, y_m, height_above_m);
  return R_ground_camera * v_camera + p_ground_camera_m;
}

Eigen::Vector2d GroundAlignedFrame::from_ground_relative(const Eigen::Vector3d& p_rel_ground_m,
                                                         double plane_below_m) const {
  const Eigen::Vector3d a =
      R_camera_aligned.transpose() * camera_from_ground_relative(p_rel_ground_m);
  if (a.z() <= 1e-9) return Eigen::Vector2d(NAN, NAN);
  return Eigen::Vector2d(a.x(), a.y()) * (plane_below_m / a.z());
}

double body_tilt_rad(const Eigen::Quaterniond& q_ground_body) {
  const Eigen::Vector3d z = q_ground_body.normalized() * Eigen::Vector3d::UnitZ();
  return std::acos(std::clamp(z.z(), -1.0, 1.0));
}

GroundAlignedFrame make_ground_frame(const CameraModel& camera,
                                     const Eigen::Quaterniond& q_ground_body,
                                     double body_height_above_ground_m,
                                     double plane_height_above_ground_m) {
  GroundAlignedFrame f;
  const Eigen::Matrix3d R_ground_body = q_ground_body.normalized().toRotationMatrix();
  f.R_ground_camera = R_ground_body * camera.R_body_camera;
  f.p_ground_camera_m = R_ground_body * camera.p_body_camera_m;
  const Eigen::Vector3d r_z = f.R_ground_camera.transpose() * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d r_x = Eigen::Vector3d::UnitY().cross(r_z);
  // Gravity along the image y axis (camera looking at the horizon, rolled 90 deg):
  // any horizontal axis will do.
  if (r_x.norm() < 1e-6) r_x = Eigen::Vector3d::UnitX().cross(r_z);
  r_x.normalize();
  const Eigen::Vector3d r_y = r_z.cross(r_x);
  f.R_camera_aligned << r_x, r_y, r_z;
  // NED z grows downwards: the camera is p_ground_camera.z below the body origin.
  f.height_m = body_height_above_ground_m - f.p_ground_camera_m.z() - plane_height_above_ground_m;
  return f;
}

}  // namespace autonomy::perception
