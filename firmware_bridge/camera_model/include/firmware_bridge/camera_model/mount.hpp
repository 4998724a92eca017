#pragma once
// Where a camera sits on the vehicle and where it looks.
//
// Frames: the body frame of the camera files (models/cameras/*.yaml) and of the
// rig is x forward, y left, z up (FLU); the autonomy works in x forward, y right,
// z down (FRD), the same frame turned 180 deg about x (to_body_frd). The optical
// frame is OpenCV's: x right, y down, z along the view. The viewing direction is
// given by yaw (about body z, positive to the left), pitch down (90 deg looks
// straight down) and roll about the viewing direction; at roll 0 the image x axis
// stays horizontal, and at 90 deg down the image top points to body forward.
//
// The angles are the mount; its rotation is evaluated in each body frame by the
// construction that end has always used (FLU: a product of angle-axis rotations,
// the renderer's; FRD: optical axis, horizontal image x and their cross product,
// the perception's). The two agree to rounding (tests/firmware_bridge_camera_model);
// keeping both keeps the rendered images and the detections, and so the run
// recordings, bit for bit what they were (a single one moves a c1_landing
// touchdown by 2 mm).

#include <Eigen/Core>

namespace firmware_bridge::camera_model {

//! A camera's pose on the body (FLU); build it with make_mount().
struct CameraMount {
  Eigen::Vector3d p_body_camera_m = Eigen::Vector3d::Zero();  //!< optical centre in body [m]
  double yaw_rad = 0;         //!< viewing direction yaw, positive to the left [rad]
  double pitch_down_rad = 0;  //!< viewing direction below the body x-y plane [rad]
  double roll_rad = 0;        //!< roll about the viewing direction [rad]
  //! Optical axes in the body frame: v_body = R_body_camera * v_camera (from the angles).
  Eigen::Matrix3d R_body_camera = Eigen::Matrix3d::Identity();
};

//! The same mount in body FRD (x forward, y right, z down), as the autonomy uses it.
struct BodyFrdMount {
  Eigen::Vector3d p_body_camera_m = Eigen::Vector3d::Zero();    //!< optical centre in body FRD [m]
  Eigen::Matrix3d R_body_camera = Eigen::Matrix3d::Identity();  //!< v_frd = R * v_camera
};

//! R_body_camera (body FLU) for a viewing direction (see the file comment) [rad].
Eigen::Matrix3d mount_rotation(double yaw_rad, double pitch_down_rad, double roll_rad);
//! The same rotation with the body frame FRD; yaw_rad is still the FLU yaw (left positive).
Eigen::Matrix3d mount_rotation_frd(double yaw_rad, double pitch_down_rad, double roll_rad);
//! A mount from its position (body FLU) [m] and viewing direction [rad].
CameraMount make_mount(const Eigen::Vector3d& p_body_camera_m, double yaw_rad,
                       double pitch_down_rad, double roll_rad);
//! The mount with the body frame FRD instead of FLU (y and z negated).
BodyFrdMount to_body_frd(const CameraMount& mount_flu);

}  // namespace firmware_bridge::camera_model
