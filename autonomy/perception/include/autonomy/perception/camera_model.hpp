#pragma once
// A camera as plain data: intrinsics, lens distortion and the mounting on the
// body, with the two projections the detector needs. The lens models are
// OpenCV's: cv::fisheye (equidistant, k1..k4) and the radial-tangential pinhole
// model (k1 k2 p1 p2 k3), so that the rig's renderer and the detector agree.
//
// Frames: camera x right, y down, z along the optical axis; body FRD.

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace autonomy::perception {

//! Lens projection model.
enum class LensModel { kPinholeRadTan, kFisheyeEquidistant };

//! One camera: intrinsics, distortion, field of view and mounting.
struct CameraModel {
  std::string name;                            //!< e.g. "bottom", "front"
  int id = 0;                                  //!< id carried by detections
  LensModel lens = LensModel::kPinholeRadTan;  //!< projection model
  int width_px = 0;                            //!< image width [px]
  int height_px = 0;                           //!< image height [px]
  double fx_px = 0, fy_px = 0;                 //!< focal lengths [px]
  double cx_px = 0, cy_px = 0;                 //!< principal point [px]
  std::vector<double> distortion;              //!< fisheye: k1..k4; pinhole: k1 k2 p1 p2 k3
  double max_incidence_rad = 1.5;  //!< largest angle of a usable ray to the optical axis [rad]
  Eigen::Matrix3d R_body_camera = Eigen::Matrix3d::Identity();  //!< v_body = R * v_camera
  Eigen::Vector3d p_body_camera_m = Eigen::Vector3d::Zero();    //!< camera centre in body [m]

  //! The camera matrix K.
  cv::Matx33d K() const;
  //! Distortion coefficients as a cv::Mat row.
  cv::Mat D() const;
  //! The calibration for images `factor` times this size (binned or rendered
  //! smaller): focal lengths scale, the principal point scales about the
  //! image edge at -0.5 (pixel centres sit at integers).
  CameraModel scaled(double factor) const {
    CameraModel out = *this;
    out.width_px = static_cast<int>(std::lround(width_px * factor));
    out.height_px = static_cast<int>(std::lround(height_px * factor));
    out.fx_px = fx_px * factor;
    out.fy_px = fy_px * factor;
    out.cx_px = (cx_px + 0.5) * factor - 0.5;
    out.cy_px = (cy_px + 0.5) * factor - 0.5;
    return out;
  }
  //! True if the pixel lies inside the image (with `border` pixels of margin).
  bool inside(double u, double v, double border = 0.0) const {
    return u >= border && v >= border && u <= width_px - 1 - border && v <= height_px - 1 - border;
  }
};

//! Rotation body <- camera for an optical axis `pitch_down_rad` below the body
//! horizontal and `yaw_rad` to the right of forward; image x stays horizontal
//! (at 90 deg down it points to body +y, image top towards forward).
Eigen::Matrix3d mount_rotation(double pitch_down_rad, double yaw_rad);

//! Projects camera-frame points to pixels with the lens model (OpenCV). Points
//! beyond max_incidence_rad or behind the camera get (-1e6, -1e6).
void project_points(const CameraModel& camera, const std::vector<cv::Point3d>& p_camera,
                    std::vector<cv::Point2d>& pixels);

//! Unprojects pixels to unit rays in the camera frame (OpenCV undistortion).
//! Pixels whose ray would lie beyond max_incidence_rad get a zero vector.
void unproject_pixels(const CameraModel& camera, const std::vector<cv::Point2d>& pixels,
                      std::vector<Eigen::Vector3d>& rays_camera);

}  // namespace autonomy::perception
