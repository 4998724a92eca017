#pragma once
// The ground-aligned camera frame of the bird's-eye transform (paper Eq. 1-3):
// r_z is gravity in camera coordinates, r_x = (0 1 0)^T x r_z, r_y = r_z x r_x.
// R_camera_aligned = (r_x r_y r_z) maps aligned coordinates to camera
// coordinates, so a pattern-plane point (X, Y) at camera height h lies along the
// camera ray R_camera_aligned * (X, Y, h). The bird's-eye image is this plane,
// scaled and shifted (K_g).

#include <Eigen/Geometry>

#include "autonomy/perception/camera_model.hpp"

namespace autonomy::perception {

//! The plane frame of one camera at one instant.
struct GroundAlignedFrame {
  Eigen::Matrix3d R_camera_aligned =
      Eigen::Matrix3d::Identity();  //!< paper R-hat (columns r_x r_y r_z)
  Eigen::Matrix3d R_ground_camera = Eigen::Matrix3d::Identity();  //!< v_ground(NED) = R * v_camera
  Eigen::Vector3d p_ground_camera_m =
      Eigen::Vector3d::Zero();  //!< camera centre - body origin, NED [m]
  double height_m = 0.0;        //!< camera height above the pattern plane [m]

  //! Camera-frame vector to the plane point (X, Y) [m].
  Eigen::Vector3d to_camera(double x_m, double y_m) const {
    return R_camera_aligned * Eigen::Vector3d(x_m, y_m, height_m);
  }
  //! Plane point hit by a camera ray; false above the horizon (depression below min_sin).
  bool to_plane(const Eigen::Vector3d& ray_camera, double min_sin, Eigen::Vector2d& xy_m) const;
  //! Plane point (X, Y) at camera height `height_m` as position relative to the body origin, NED
  //! [m].
  Eigen::Vector3d to_ground_relative(double x_m, double y_m, double height_above_m) const;
  //! Inverse of to_ground_relative for a point in the pattern plane.
  Eigen::Vector2d from_ground_relative(const Eigen::Vector3d& p_rel_ground_m) const {
    return from_ground_relative(p_rel_ground_m, height_m);
  }
  //! The same for a plane `plane_below_m` under the camera; NaN behind or above it.
  Eigen::Vector2d from_ground_relative(const Eigen::Vector3d& p_rel_ground_m,
                                       double plane_below_m) const;
  //! Camera-frame vector to a point given relative to the body origin in NED [m].
  Eigen::Vector3d camera_from_ground_relative(const Eigen::Vector3d& p_rel_ground_m) const {
    return R_ground_camera.transpose() * (p_rel_ground_m - p_ground_camera_m);
  }
};

//! Angle of the body's z axis from the vertical [rad].
double body_tilt_rad(const Eigen::Quaterniond& q_ground_body);

//! Builds the frame from the attitude (v_ground = q_ground_body * v_body, NED/FRD),
//! the body height above ground and the pattern plane's height above ground.
GroundAlignedFrame make_ground_frame(const CameraModel& camera,
                                     const Eigen::Quaterniond& q_ground_body,
                                     double body_height_above_ground_m,
                                     double plane_height_above_ground_m);

}  // namespace autonomy::perception
