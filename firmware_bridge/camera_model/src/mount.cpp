#include "firmware_bridge/camera_model/mount.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace firmware_bridge::camera_model {

Eigen::Matrix3d mount_rotation(double yaw_rad, double pitch_down_rad, double roll_rad) {
  // View frame: x along the view, y left, z up; yaw about z, then pitch down
  // (a positive rotation about y tips x towards -z), then roll about the view.
  const Eigen::Matrix3d R_body_view = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(pitch_down_rad, Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                                          .toRotationMatrix();
  // Optical axes in the view frame: x right = -y, y down = -z, z along = x.
  Eigen::Matrix3d R_view_optical;
  R_view_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return R_body_view * R_view_optical;
}

Eigen::Matrix3d mount_rotation_frd(double yaw_rad, double pitch_down_rad, double roll_rad) {
  // In FRD yaw is positive to the right and pitch down is towards +z: the optical
  // axis z, the horizontal image x at roll 0, and y = z x x.
  const double yaw_frd = 0.0 - yaw_rad;  // not -yaw_rad: a yaw of 0 stays +0
  const double cp = std::cos(pitch_down_rad), sp = std::sin(pitch_down_rad);
  const Eigen::Vector3d z(cp * std::cos(yaw_frd), cp * std::sin(yaw_frd), sp);
  Eigen::Vector3d x(-std::sin(yaw_frd), std::cos(yaw_frd), 0.0);
  Eigen::Vector3d y = z.cross(x);
  if (roll_rad != 0.0) {  // roll 0 leaves the axes exactly as built
    const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
    const Eigen::Vector3d x_rolled = cr * x + sr * y;
    y = cr * y - sr * x;
    x = x_rolled;
  }
  Eigen::Matrix3d R_frd_camera;
  R_frd_camera << x, y, z;
  return R_frd_camera;
}

CameraMount make_mount(const Eigen::Vector3d& p_body_camera_m, double yaw_rad,
                       double pitch_down_rad, double roll_rad) {
  CameraMount m;
  m.p_body_camera_m = p_body_camera_m;
  m.yaw_rad = yaw_rad;
  m.pitch_down_rad = pitch_down_rad;
  m.roll_rad = roll_rad;
  m.R_body_camera = mount_rotation(yaw_rad, pitch_down_rad, roll_rad);
  return m;
}

BodyFrdMount to_body_frd(const CameraMount& m) {
  BodyFrdMount out;
  // 0.0 - v rather than -v, so that a zero stays +0 as written in a file.
  out.p_body_camera_m = Eigen::Vector3d(m.p_body_camera_m.x(), 0.0 - m.p_body_camera_m.y(),
                                        0.0 - m.p_body_camera_m.z());
  out.R_body_camera = mount_rotation_frd(m.yaw_rad, m.pitch_down_rad, m.roll_rad);
  return out;
}

}  // namespace firmware_bridge::camera_model
