#pragma once
// A camera as the detector sees it: the shared camera description
// (firmware_bridge/camera_model: lens, resolution, mount, read from the same
// models/cameras/*.yaml the rig renders with) in the autonomy's body frame, the
// id its detections carry and the field it uses, with the two projections the
// detector needs.
//
// Frames: camera x right, y down, z along the optical axis; body FRD.

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "firmware_bridge/camera_model/camera_description.hpp"

namespace autonomy::perception {

using firmware_bridge::camera_model::LensType;

//! One camera: lens (intrinsics, distortion, resolution), usable field and mounting.
struct CameraModel {
  std::string name;                               //!< e.g. "bottom", "front"
  int id = 0;                                     //!< id carried by detections
  firmware_bridge::camera_model::LensModel lens;  //!< the camera file's lens
  double max_incidence_rad = 1.5;  //!< largest angle of a usable ray to the optical axis [rad]
  Eigen::Matrix3d R_body_camera = Eigen::Matrix3d::Identity();  //!< v_body = R * v_camera (FRD)
  Eigen::Vector3d p_body_camera_m = Eigen::Vector3d::Zero();    //!< camera centre in body FRD [m]

  //! Image width [px].
  int width_px() const { return lens.width_px; }
  //! Image height [px].
  int height_px() const { return lens.height_px; }
  //! The camera matrix K (for OpenCV).
  cv::Matx33d K() const;
  //! Distortion coefficients as a cv::Mat row (fisheye: k1..k4; pinhole: k1 k2 p1 p2 k3).
  cv::Mat D() const;
  //! The calibration for images `factor` times this size (binned or rendered
  //! smaller): focal lengths scale, the principal point scales about the
  //! image edge at -0.5 (pixel centres sit at integers).
  CameraModel scaled(double factor) const {
    CameraModel out = *this;
    out.lens = lens.scaled(factor);
    return out;
  }
  //! True if the pixel lies inside the image (with `border` pixels of margin).
  bool inside(double u, double v, double border = 0.0) const {
    return u >= border && v >= border && u <= lens.width_px - 1 - border &&
           v <= lens.height_px - 1 - border;
  }
};

//! Projects camera-frame points to pixels with the lens model. Points beyond
//! max_incidence_rad (and 88 deg) or behind the camera get (-1e6, -1e6).
void project_points(const CameraModel& camera, const std::vector<cv::Point3d>& p_camera,
                    std::vector<cv::Point2d>& pixels);

//! Unprojects pixels to unit rays in the camera frame. Pixels whose ray would
//! lie beyond max_incidence_rad (or 88 deg) get a zero vector.
void unproject_pixels(const CameraModel& camera, const std::vector<cv::Point2d>& pixels,
                      std::vector<Eigen::Vector3d>& rays_camera);

}  // namespace autonomy::perception
