#pragma once
// The lens models of every camera, defined once for the rig's renderer and the
// autonomy's perception, in OpenCV's conventions (tests/firmware_bridge_camera_model
// checks them against cv::fisheye and cv::projectPoints):
//
//   equidistant  cv::fisheye:  theta = angle off the optical axis,
//                theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8),
//                (x', y') = theta_d (X, Y) / sqrt(X^2 + Y^2)
//   radtan       cv::projectPoints with (k1, k2, p1, p2, k3):
//                x = X/Z, y = Y/Z, r^2 = x^2 + y^2,
//                x' = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
//                y' = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
//   then u = fx x' + cx, v = fy y' + cy (pixel centres at integer coordinates).
//
// The camera's optical frame is OpenCV's: x right, y down, z along the optical
// axis. The equidistant model takes theta = atan2(sqrt(X^2+Y^2), Z), which equals
// cv::fisheye's atan(r) in front of the lens and extends it past 90 degrees, as a
// 195-degree lens needs; cv::fisheye itself cannot project points behind z = 0.

#include <Eigen/Core>
#include <array>
#include <optional>

namespace firmware_bridge::camera_model {

//! Projection model of a lens.
enum class LensType {
  equidistant,  //!< cv::fisheye: k1..k4
  radtan        //!< pinhole with radial-tangential distortion: k1 k2 p1 p2 k3
};

//! A lens on its sensor: resolution, intrinsics, distortion and field.
struct LensModel {
  LensType type = LensType::radtan;  //!< projection model
  int width_px = 0;                  //!< image width [px]
  int height_px = 0;                 //!< image height [px]
  double fx_px = 0, fy_px = 0;       //!< focal lengths [px]
  double cx_px = 0, cy_px = 0;       //!< principal point [px] (pixel centres at integers)
  //! equidistant: k1..k4 (index 4 unused); radtan: k1, k2, p1, p2, k3 (OpenCV order)
  std::array<double, 5> distortion{};
  //! Rays further off the optical axis than this do not reach the sensor [rad]
  //! (the image circle of a fisheye; for radtan the angle where the model stops being monotonic).
  double max_half_angle_rad = 1.5;

  //! Pixel of a point given in the optical frame; nullopt when outside the lens's field
  //! (behind it, past max_half_angle_rad). The pixel may lie outside the image.
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  //! Unit ray in the optical frame through pixel (u, v); nullopt when no ray maps there.
  std::optional<Eigen::Vector3d> unproject(const Eigen::Vector2d& pixel) const;
  //! True if the pixel lies on the sensor: u in [-0.5, width - 0.5), v likewise.
  bool in_image(const Eigen::Vector2d& pixel) const;
  //! The same lens for an image scaled by `factor` (intrinsics scaled, distortion kept).
  LensModel scaled(double factor) const;

  //! Number of distortion coefficients the model uses (equidistant 4, radtan 5).
  int distortion_count() const { return type == LensType::equidistant ? 4 : 5; }

  //! Distorted normalised coordinates for a ray at angle theta (equidistant: theta_d(theta)).
  double fisheye_theta_d(double theta) const;
  //! Distorted normalised point of an undistorted one (radtan).
  Eigen::Vector2d radtan_distort(const Eigen::Vector2d& xy) const;
};

}  // namespace firmware_bridge::camera_model
